#include "microsteer/pipeline/SettingsRanges.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "SettingsEnumNames.h"
#include "microsteer/camera/OpenCameraSource.h"
#include "microsteer/coils/OpenAmplifier.h"
#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/pipeline/SettingsTable.h"

namespace microsteer::pipeline {

namespace {

// Whole numbers as whole numbers (a range of 16 .. 16384 px), others as %g.
std::string number(double v) {
    char text[64];
    if (std::isfinite(v) && std::floor(v) == v && std::abs(v) < 1e15)
        std::snprintf(text, sizeof text, "%.0f", v);
    else
        std::snprintf(text, sizeof text, "%g", v);
    return text;
}

template <class T>
constexpr bool kIsOptional = false;
template <class T>
constexpr bool kIsOptional<std::optional<T>> = true;

// A number, or an optional number, as opposed to a flag, a name or text.
template <class T>
constexpr bool kIsNumber = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
template <class T>
constexpr bool kIsNumber<std::optional<T>> = kIsNumber<T>;

// Checks every number of the table against its range; keeps the first failure.
class RangeChecker {
  public:
    void section(std::string_view name) { section_ = name; }
    template <class T>
    void operator()(const char*, const T&) {
        static_assert(!kIsNumber<T>, "every number in SettingsTable.h needs a range");
    }
    template <class T>
    void operator()(const char* key, const T& value, const SettingRange& range) {
        if (!error_)
            check(std::string(section_) + "." + key, value, range);
    }
    const std::optional<std::string>& error() const { return error_; }

  private:
    void checkNumber(const std::string& key, double v, const SettingRange& range) {
        if (!range.contains(v))
            error_ = key + " is " + number(v) + "; it must be within " + rangeText(range);
    }
    template <class T>
    void check(const std::string& key, const T& value, const SettingRange& range) {
        if constexpr (kIsOptional<T>) {
            if (value)
                check(key, *value, range);
        } else if constexpr (std::is_arithmetic_v<T>) {
            checkNumber(key, static_cast<double>(value), range);
        } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
            checkNumber(key, static_cast<double>(value.count()), range);
        } else if constexpr (std::is_same_v<T, LabVec_um>) {
            checkNumber(key + ".x", value.x, range);
            checkNumber(key + ".y", value.y, range);
        } else if constexpr (std::is_same_v<T, CoilCurrents_A>) {
            for (std::size_t k = 0; k < value.size(); ++k)
                checkNumber(key + "[" + std::to_string(k) + "]", value[k], range);
        } else if constexpr (std::is_same_v<T, camera::GenicamRoi>) {
            checkNumber(key + "[0]", value.x_px, range);
            checkNumber(key + "[1]", value.y_px, range);
            checkNumber(key + "[2]", value.width_px, range);
            checkNumber(key + "[3]", value.height_px, range);
        } else {
            static_assert(sizeof(T) == 0, "no range check for this type");
        }
    }

    std::string_view section_;
    std::optional<std::string> error_;
};

// Finds the range of one setting by its "section.key" name.
class RangeFinder {
  public:
    explicit RangeFinder(std::string_view wanted) : wanted_(wanted) {}
    void section(std::string_view name) { section_ = name; }
    template <class T>
    void operator()(const char*, const T&) {}
    template <class T>
    void operator()(const char* key, const T&, const SettingRange& range) {
        if (!found_ && wanted_.size() == section_.size() + 1 + std::string_view(key).size() &&
            wanted_.substr(0, section_.size()) == section_ && wanted_[section_.size()] == '.' &&
            wanted_.substr(section_.size() + 1) == key)
            found_ = range;
    }
    const std::optional<SettingRange>& found() const { return found_; }

  private:
    std::string_view wanted_;
    std::string_view section_;
    std::optional<SettingRange> found_;
};

Error invalid(const std::string& message) {
    return makeError(ErrorCategory::InvalidArgument, message);
}

// The um/px the detector will see: the simulator's own, or the real camera's.
double detectorUmPerPx(const PipelineSettings& s) {
    return s.source.spec == "sim" ? s.simulation.um_per_px : s.source.um_per_px;
}

Result<void> checkSimulation(const sim::SimulationSettings& sim) {
    const double steps_per_frame = 1.0 / (sim.fps * sim.internal_step_s);
    if (steps_per_frame > kMaxSimulationStepsPerFrame) {
        return invalid("simulation.internal_step_s " + number(sim.internal_step_s) +
                       " at simulation.fps " + number(sim.fps) + " is " +
                       number(std::round(steps_per_frame)) +
                       " integration steps per frame; at most " +
                       number(kMaxSimulationStepsPerFrame) + " (a larger step or frame rate)");
    }
    const double particles = 1.0 + sim.distractor_count + sim.debris_count;
    const double pair_steps = steps_per_frame * particles * (particles + 1.0) / 2.0;
    if (pair_steps > kMaxSimulationPairStepsPerFrame) {
        return invalid("simulation.distractor_count " + number(sim.distractor_count) +
                       " and simulation.debris_count " + number(sim.debris_count) + " at " +
                       number(std::round(steps_per_frame)) + " integration steps per frame are " +
                       number(pair_steps) + " particle-pair checks per frame; at most " +
                       number(kMaxSimulationPairStepsPerFrame) +
                       " (fewer particles, a larger internal_step_s or a higher fps)");
    }
    const double width_um = sim.width_px * sim.um_per_px;
    const double height_um = sim.height_px * sim.um_per_px;
    if (const auto& p = sim.start_position_um;
        p && !(p->x >= 0.0 && p->x <= width_um && p->y >= 0.0 && p->y <= height_um)) {
        return invalid("simulation.start_position_um is [" + number(p->x) + ", " + number(p->y) +
                       "]; it must be inside the view, 0 .. " + number(width_um) + " x 0 .. " +
                       number(height_um) + " um");
    }
    try {
        sim.validate();  // the simulator's own rules that tie knobs together (the chamber)
    } catch (const std::exception& e) {
        return invalid(e.what());
    }
    return {};
}

Result<void> checkDetection(const PipelineSettings& s) {
    const vision::DetectorSettings& d = s.tracking.detector;
    const double diameter_px = d.diameter_px ? *d.diameter_px : d.diameter_um / detectorUmPerPx(s);
    if (!(diameter_px >= kMinDetectorDiameter_px && diameter_px <= kMaxDetectorDiameter_px)) {
        return invalid((d.diameter_px ? std::string("detector.diameter_px ")
                                      : "detector.diameter_um " + number(d.diameter_um) +
                                            " um at " + number(detectorUmPerPx(s)) + " um/px is ") +
                       number(diameter_px) + " px; it must be within " +
                       number(kMinDetectorDiameter_px) + " .. " + number(kMaxDetectorDiameter_px) +
                       " px");
    }
    if (d.min_diameter_um && d.max_diameter_um && *d.min_diameter_um > *d.max_diameter_um)
        return invalid("detector.min_diameter_um is above detector.max_diameter_um");
    if (d.radial_inner_fraction >= d.radial_outer_fraction)
        return invalid("detector.radial_inner_fraction must be below radial_outer_fraction");
    // The search region must hold the whole robot plus its gate, and stay cheap to search.
    const auto& roi = s.tracking.roi_size_um;
    if (roi && !(*roi >= 2.0 * d.diameter_um && *roi <= 40.0 * d.diameter_um)) {
        return invalid("tracking.roi_size_um is " + number(*roi) +
                       "; it must be between 2 and 40 robot diameters (detector.diameter_um), " +
                       number(2.0 * d.diameter_um) + " .. " + number(40.0 * d.diameter_um) +
                       " um, or null for the default of 4");
    }
    return {};
}

Result<void> checkControlAndDevices(const PipelineSettings& s) {
    if (s.control.adaptive_window_min_s > s.control.adaptive_window_max_s)
        return invalid("control.adaptive_window_min_s is above control.adaptive_window_max_s");
    if (const auto& roi = s.source.genicam.roi; roi && (roi->width_px < 1 || roi->height_px < 1))
        return invalid("source.genicam_roi_px: width and height must be at least 1 px");
    if (Result<void> source = checkSourceSpec(s.source.spec); !source)
        return invalid("source.spec: " + source.error().message);
    if (s.coils.protocol != "v1" && s.coils.protocol != "serialtransfer" &&
        s.coils.protocol != "serialtransfer-main2")
        return invalid("coils.protocol is '" + s.coils.protocol +
                       "'; use v1, serialtransfer or serialtransfer-main2");
    if (s.coils.spec != "sim") {
        Result<coils::AmplifierSpec> coils = coils::AmplifierSpec::fromStrings(
            s.coils.spec, s.coils.protocol, static_cast<std::uint32_t>(s.coils.baud));
        if (!coils)
            return invalid("coils.spec: " + coils.error().message);
    }
    return s.coils.limits.validate();
}

// One row of docs/settings.md per setting.
class TableWriter {
  public:
    explicit TableWriter(nlohmann::json defaults) : defaults_(std::move(defaults)) {}
    void section(std::string_view name) { section_ = std::string(name); }
    template <class T>
    void operator()(const char* key, const T& value) {
        row(key, kind(value), "");
    }
    template <class T>
    void operator()(const char* key, const T& value, const SettingRange& range) {
        row(key, kind(value), rangeText(range));
    }
    std::string text() const { return out_.str(); }

  private:
    template <class T>
    static std::string kind(const T&) {
        if constexpr (kIsOptional<T>) {
            return kind(typename T::value_type{}) + " or null";
        } else if constexpr (kIsNamedEnum<T>) {
            std::string names;
            for (const auto& [v, name] : EnumNames<T>::kNames)
                names += (names.empty() ? "" : ", ") + std::string(name);
            return "one of " + names;
        } else if constexpr (std::is_same_v<T, bool>) {
            return "true or false";
        } else if constexpr (std::is_same_v<T, std::string>) {
            return "text";
        } else if constexpr (std::is_integral_v<T> ||
                             std::is_same_v<T, std::chrono::milliseconds>) {
            return "whole number";
        } else if constexpr (std::is_floating_point_v<T>) {
            return "number";
        } else if constexpr (std::is_same_v<T, LabVec_um>) {
            return "[x, y]";
        } else if constexpr (std::is_same_v<T, CoilCurrents_A>) {
            return "[six numbers]";
        } else {
            static_assert(std::is_same_v<T, camera::GenicamRoi>, "no description for this type");
            return "[x, y, width, height]";
        }
    }
    void row(const char* key, const std::string& kind, const std::string& range) {
        const std::string shown_default = defaults_.at(section_).at(key).dump();
        out_ << "| `" << section_ << "." << key << "` | " << kind << " | " << range << " | `"
             << shown_default << "` |\n";
    }

    nlohmann::json defaults_;
    std::string section_;
    std::ostringstream out_;
};

}  // namespace

std::string rangeText(const SettingRange& range) {
    std::string text = number(range.min) + " .. " + number(range.max);
    if (!range.unit.empty())
        text += " " + std::string(range.unit);
    if (range.also)
        text += " (or " + number(*range.also) + ": " + std::string(range.also_means) + ")";
    return text;
}

Result<void> checkSourceSpec(const std::string& spec) {
    if (spec == "sim")
        return {};
    if (spec.starts_with("replay:")) {
        if (spec.size() == 7)
            return invalid("source 'replay:' needs a recording, e.g. replay:run-raw.mkv");
        return {};
    }
    return camera::checkCameraSpec(spec);
}

Result<void> validateSettings(const PipelineSettings& settings) {
    RangeChecker ranges;
    visitSettings(ranges, settings);
    if (ranges.error())
        return invalid(*ranges.error());
    if (Result<void> sim = checkSimulation(settings.simulation); !sim)
        return sim;
    if (Result<void> detection = checkDetection(settings); !detection)
        return detection;
    return checkControlAndDevices(settings);
}

std::optional<SettingRange> findSettingRange(std::string_view section_dot_key) {
    const PipelineSettings defaults;
    RangeFinder finder(section_dot_key);
    visitSettings(finder, defaults);
    return finder.found();
}

std::string settingsRangeTableMarkdown() {
    const PipelineSettings defaults{};
    TableWriter table(nlohmann::json::parse(toJson(defaults)));
    visitSettings(table, defaults);
    return "| key | value | range | default |\n| --- | --- | --- | --- |\n" + table.text();
}

}  // namespace microsteer::pipeline
