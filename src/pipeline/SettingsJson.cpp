#include "microsteer/pipeline/SettingsJson.h"

#include "SettingsEnumNames.h"
#include "microsteer/pipeline/SettingsRanges.h"
#include "microsteer/pipeline/SettingsTable.h"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace microsteer::pipeline {

namespace {

using nlohmann::json;

// Thrown while reading; turned into an Error naming the key.
struct BadKey : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Writes each field into a JSON object.
class Writer {
  public:
    explicit Writer(json& object) : object_(object) {}
    template <class T>
    void operator()(const char* key, const T& value) {
        object_[key] = encode(value);
    }
    template <class T>
    void operator()(const char* key, const T& value, const SettingRange&) {
        object_[key] = encode(value);
    }

  private:
    template <class T>
    static json encode(const T& value) {
        if constexpr (kIsNamedEnum<T>) {
            for (const auto& [v, name] : EnumNames<T>::kNames)
                if (v == value)
                    return std::string(name);
            return nullptr;
        } else if constexpr (std::is_same_v<T, LabVec_um>) {
            return json::array({value.x, value.y});
        } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
            return value.count();
        } else if constexpr (std::is_same_v<T, CoilCurrents_A>) {
            return json(std::vector<double>(value.begin(), value.end()));
        } else if constexpr (std::is_same_v<T, camera::GenicamRoi>) {
            return json::array({value.x_px, value.y_px, value.width_px, value.height_px});
        } else {
            return value;
        }
    }
    template <class T>
    static json encode(const std::optional<T>& value) {
        return value ? encode(*value) : json(nullptr);
    }

    json& object_;
};

// Reads each field present in a JSON object; remembers which keys it used.
class Reader {
  public:
    Reader(const json& object, std::string path) : object_(object), path_(std::move(path)) {
        if (!object_.is_object())
            throw BadKey(path_ + ": expected an object");
    }
    template <class T>
    void operator()(const char* key, T& value) {
        used_.push_back(key);
        const auto it = object_.find(key);
        if (it == object_.end())
            return;
        decode(*it, value, path_ + "." + key);
    }
    // The range itself is checked on the whole settings afterwards (validateSettings); here
    // only whether a whole number fits its field at all (-1 must not wrap into a seed).
    template <class T>
    void operator()(const char* key, T& value, const SettingRange& range) {
        range_ = &range;
        (*this)(key, value);
        range_ = nullptr;
    }
    // Every key of the object must be one we know: a typo must not pass silently.
    void rejectUnknownKeys() const {
        for (const auto& [key, unused] : object_.items()) {
            if (std::find(used_.begin(), used_.end(), key) == used_.end())
                throw BadKey(path_ + "." + key + ": unknown key" + renamedTo(path_ + "." + key));
        }
    }

  private:
    // Keys of earlier versions that now have another name and unit: say which.
    static std::string renamedTo(const std::string& old_key) {
        if (old_key == "control.adaptive_n_min")
            return " (now control.adaptive_window_min_s, in seconds: 0.1 is 4 frames at 30 fps)";
        if (old_key == "control.adaptive_n_max")
            return " (now control.adaptive_window_max_s, in seconds: 1.47 is 45 frames at 30 fps)";
        return "";
    }
    // Whether the JSON integer j is representable in T.
    template <class T>
    static bool fits(const json& j) {
        if (j.is_number_unsigned())
            return j.get<std::uint64_t>() <=
                   static_cast<std::uint64_t>(std::numeric_limits<T>::max());
        const std::int64_t v = j.get<std::int64_t>();
        if constexpr (std::is_unsigned_v<T>)
            return v >= 0 && static_cast<std::uint64_t>(v) <= std::numeric_limits<T>::max();
        else
            return v >= std::numeric_limits<T>::min() && v <= std::numeric_limits<T>::max();
    }

    template <class T>
    void decode(const json& j, T& value, const std::string& where) const {
        if constexpr (kIsNamedEnum<T>) {
            if (j.is_string()) {
                for (const auto& [v, name] : EnumNames<T>::kNames) {
                    if (name == j.get<std::string>()) {
                        value = v;
                        return;
                    }
                }
            }
            std::string valid;
            for (const auto& [v, name] : EnumNames<T>::kNames)
                valid += (valid.empty() ? "" : ", ") + std::string(name);
            throw BadKey(where + ": expected one of " + valid + ", got " + j.dump());
        } else if constexpr (std::is_same_v<T, bool>) {
            if (!j.is_boolean())
                throw BadKey(where + ": expected true or false, got " + j.dump());
            value = j.get<bool>();
        } else if constexpr (std::is_integral_v<T>) {
            if (!j.is_number_integer())
                throw BadKey(where + ": expected a whole number, got " + j.dump());
            if (!fits<T>(j))
                throw BadKey(where + " is " + j.dump() + "; it must be within " +
                             (range_ ? rangeText(*range_) : std::string("the field's type")));
            value = j.get<T>();
        } else if constexpr (std::is_floating_point_v<T>) {
            if (!j.is_number())
                throw BadKey(where + ": expected a number, got " + j.dump());
            value = j.get<T>();
        } else if constexpr (std::is_same_v<T, std::string>) {
            if (!j.is_string())
                throw BadKey(where + ": expected a string, got " + j.dump());
            value = j.get<std::string>();
        } else if constexpr (std::is_same_v<T, LabVec_um>) {
            if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number())
                throw BadKey(where + ": expected [x_um, y_um], got " + j.dump());
            value = LabVec_um{j[0].get<double>(), j[1].get<double>()};
        } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
            if (!j.is_number_integer())
                throw BadKey(where + ": expected milliseconds, got " + j.dump());
            value = std::chrono::milliseconds(j.get<long long>());
        } else if constexpr (std::is_same_v<T, CoilCurrents_A>) {
            if (!j.is_array() || j.size() != value.size())
                throw BadKey(where + ": expected six currents in A, got " + j.dump());
            for (std::size_t i = 0; i < value.size(); ++i) {
                if (!j[i].is_number())
                    throw BadKey(where + ": expected numbers, got " + j.dump());
                value[i] = j[i].get<double>();
            }
        } else if constexpr (std::is_same_v<T, camera::GenicamRoi>) {
            if (!j.is_array() || j.size() != 4)
                throw BadKey(where + ": expected [x_px, y_px, width_px, height_px], got " +
                             j.dump());
            for (const auto& v : j) {
                if (!v.is_number_integer())
                    throw BadKey(where + ": expected whole numbers of pixels, got " + j.dump());
            }
            value = camera::GenicamRoi{j[0].get<int>(), j[1].get<int>(), j[2].get<int>(),
                                       j[3].get<int>()};
        } else {
            static_assert(sizeof(T) == 0, "no JSON reader for this type");
        }
    }
    template <class T>
    void decode(const json& j, std::optional<T>& value, const std::string& where) const {
        if (j.is_null()) {
            value.reset();
            return;
        }
        T inner{};
        decode(j, inner, where);
        value = inner;
    }

    const json& object_;
    std::string path_;
    std::vector<std::string> used_;
    const SettingRange* range_{nullptr};  // of the field being read, if it has one
};

template <class S, class Fields>
void writeSection(json& root, const char* name, const S& section, Fields fields) {
    json object = json::object();
    Writer w(object);
    fields(w, section);
    root[name] = std::move(object);
}

template <class S, class Fields>
void readSection(const json& root, const char* name, S& section, Fields fields) {
    const auto it = root.find(name);
    if (it == root.end())
        return;
    Reader r(*it, name);
    fields(r, section);
    r.rejectUnknownKeys();
}

}  // namespace

std::string toJson(const PipelineSettings& s) {
    json root = json::object();
    root["microsteer_settings_version"] = kSettingsVersion;
    writeSection(root, "source", s.source, [](auto& v, auto& x) { sourceFields(v, x); });
    writeSection(root, "simulation", s.simulation,
                 [](auto& v, auto& x) { simulationFields(v, x); });
    writeSection(root, "detector", s.tracking.detector,
                 [](auto& v, auto& x) { detectorFields(v, x); });
    writeSection(root, "tracking", s.tracking, [](auto& v, auto& x) { trackingFields(v, x); });
    writeSection(root, "control", s.control, [](auto& v, auto& x) { controlFields(v, x); });
    writeSection(root, "coils", s.coils, [](auto& v, auto& x) { coilFields(v, x); });
    writeSection(root, "loop", s.loop, [](auto& v, auto& x) { loopFields(v, x); });
    writeSection(root, "field", s.field, [](auto& v, auto& x) { fieldModeFields(v, x); });
    return root.dump(2);
}

Result<PipelineSettings> settingsFromJson(const std::string& text,
                                          const PipelineSettings& defaults) {
    PipelineSettings s = defaults;
    try {
        const json root = json::parse(text);
        if (!root.is_object())
            throw BadKey("settings: expected a JSON object at the top");
        static constexpr std::array<std::string_view, 9> kSections{"microsteer_settings_version",
                                                                   "source",
                                                                   "simulation",
                                                                   "detector",
                                                                   "tracking",
                                                                   "control",
                                                                   "coils",
                                                                   "loop",
                                                                   "field"};
        for (const auto& [key, unused] : root.items()) {
            if (std::find(kSections.begin(), kSections.end(), key) == kSections.end())
                throw BadKey(key +
                             ": unknown section (valid: source, simulation, detector, "
                             "tracking, control, coils, loop, field)");
        }
        if (const auto version = root.find("microsteer_settings_version");
            version != root.end() && *version != json(kSettingsVersion)) {
            throw BadKey("microsteer_settings_version is " + version->dump() +
                         ": this build reads version " + std::to_string(kSettingsVersion) +
                         " only");
        }
        readSection(root, "source", s.source, [](auto& v, auto& x) { sourceFields(v, x); });
        readSection(root, "simulation", s.simulation,
                    [](auto& v, auto& x) { simulationFields(v, x); });
        readSection(root, "detector", s.tracking.detector, [](auto& v, auto& x) {
            detectorFields(v, x);
            // Retired: a floor relative to the container's full scale (issue 19); accepted in
            // older files and ignored (min_threshold_steps replaces it).
            double min_contrast_fraction = 0.0;
            v("min_contrast_fraction", min_contrast_fraction);
        });
        readSection(root, "tracking", s.tracking, [](auto& v, auto& x) { trackingFields(v, x); });
        // Detector settings in a file that does not say where they come from were written by
        // hand or by an older version: they are the user's choice, for any source.
        const auto tracking = root.find("tracking");
        if (root.contains("detector") &&
            (tracking == root.end() || !tracking->contains("detector_origin"))) {
            s.tracking.detector_origin = DetectorOrigin::Chosen;
            s.tracking.detector_source.clear();
        }
        readSection(root, "control", s.control, [](auto& v, auto& x) { controlFields(v, x); });
        readSection(root, "coils", s.coils, [](auto& v, auto& x) { coilFields(v, x); });
        readSection(root, "loop", s.loop, [](auto& v, auto& x) { loopFields(v, x); });
        readSection(root, "field", s.field, [](auto& v, auto& x) { fieldModeFields(v, x); });
    } catch (const json::parse_error& e) {
        return makeError(ErrorCategory::InvalidArgument, std::string("settings JSON: ") + e.what());
    } catch (const std::exception& e) {
        return makeError(ErrorCategory::InvalidArgument, std::string("settings: ") + e.what());
    }
    if (Result<void> valid = validateSettings(s); !valid)
        return makeError(ErrorCategory::InvalidArgument, "settings: " + valid.error().message);
    return s;
}

Result<PipelineSettings> settingsFromJsonFile(const std::filesystem::path& path,
                                              const PipelineSettings& defaults) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return makeError(ErrorCategory::InvalidArgument,
                         "settings file '" + path.string() + "': cannot open it");
    }
    // Read at most one byte more than a settings file may hold: /dev/zero or a huge file is
    // refused instead of filling the memory.
    std::string text(kMaxSettingsFileBytes + 1, '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSettingsFileBytes) {
        return makeError(ErrorCategory::InvalidArgument,
                         "settings file '" + path.string() + "': larger than " +
                             std::to_string(kMaxSettingsFileBytes / 1024) +
                             " KiB, so not a settings file (one is about 6 KiB)");
    }
    Result<PipelineSettings> s = settingsFromJson(text, defaults);
    if (!s)
        return makeError(s.error().category, path.string() + ": " + s.error().message);
    return s;
}

}  // namespace microsteer::pipeline
