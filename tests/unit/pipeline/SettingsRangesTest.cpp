// Every setting's range, driven by the one table (pipeline/SettingsTable.h): each number below
// its minimum, above its maximum, NaN and of the wrong type is an error naming its key; the
// rules that tie settings together; the table in docs/settings.md is the table in code.

#include "microsteer/pipeline/SettingsRanges.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "microsteer/pipeline/SettingsJson.h"
#include "microsteer/pipeline/SettingsTable.h"

namespace microsteer::pipeline {
namespace {

using nlohmann::json;

// How a setting's value is written in JSON.
enum class Shape { Number, WholeNumber, Pair, Six, Four };

struct Entry {
    std::string section;
    std::string key;
    SettingRange range;
    Shape shape;
    std::string name() const { return section + "." + key; }
};

template <class T>
struct Unwrap {
    using type = T;
};
template <class T>
struct Unwrap<std::optional<T>> {
    using type = T;
};

template <class T>
Shape shapeOf() {
    using U = typename Unwrap<T>::type;
    if constexpr (std::is_same_v<U, LabVec_um>)
        return Shape::Pair;
    else if constexpr (std::is_same_v<U, CoilCurrents_A>)
        return Shape::Six;
    else if constexpr (std::is_same_v<U, camera::GenicamRoi>)
        return Shape::Four;
    else if constexpr (std::is_floating_point_v<U>)
        return Shape::Number;
    else
        return Shape::WholeNumber;  // integers and milliseconds
}

// Collects every ranged setting of the table.
struct Collector {
    std::string current;
    std::vector<Entry> entries;
    void section(std::string_view name) { current = std::string(name); }
    template <class T>
    void operator()(const char*, const T&) {}
    template <class T>
    void operator()(const char* key, const T&, const SettingRange& range) {
        entries.push_back({current, key, range, shapeOf<T>()});
    }
};

std::vector<Entry> everyRangedSetting() {
    Collector c;
    const PipelineSettings defaults{};
    visitSettings(c, defaults);
    return c.entries;
}

json valueIn(Shape shape, double v) {
    switch (shape) {
        case Shape::Number:
            return v;
        case Shape::WholeNumber:
            return v < 0 ? json(static_cast<std::int64_t>(v)) : json(static_cast<std::uint64_t>(v));
        case Shape::Pair:
            return json::array({v, v});
        case Shape::Six:
            return json::array({v, v, v, v, v, v});
        case Shape::Four: {
            const auto i = static_cast<std::int64_t>(v);
            return json::array({i, i, i, i});
        }
    }
    return nullptr;
}

std::string errorOf(const Entry& e, const json& value) {
    json root = json::object();
    root[e.section][e.key] = value;
    const Result<PipelineSettings> s = settingsFromJson(root.dump());
    return s ? std::string("(accepted)") : s.error().message;
}

// Just outside the range: a whole step for whole numbers, a relative 1e-6 for the others.
double below(const Entry& e) {
    return e.shape == Shape::Number || e.shape == Shape::Pair || e.shape == Shape::Six
               ? e.range.min - std::max(1e-6 * std::abs(e.range.min), 1e-9)
               : e.range.min - 1.0;
}
double above(const Entry& e) {
    return e.shape == Shape::Number || e.shape == Shape::Pair || e.shape == Shape::Six
               ? e.range.max + std::max(1e-6 * std::abs(e.range.max), 1e-9)
               : e.range.max + 1.0;
}

TEST(SettingsRanges, TheDefaultsAndEveryModesDefaultsAreInRange) {
    EXPECT_TRUE(validateSettings(PipelineSettings{}).ok())
        << validateSettings(PipelineSettings{}).error().message;
    for (auto mode : {control::ControllerMode::Paper, control::ControllerMode::PaperAsCoded,
                      control::ControllerMode::Adaptive}) {
        PipelineSettings s;
        s.control = control::ControllerSettings::forMode(mode);
        EXPECT_TRUE(validateSettings(s).ok()) << validateSettings(s).error().message;
    }
}

TEST(SettingsRanges, EveryNumberHasARangeThatHoldsItsDefault) {
    const std::vector<Entry> entries = everyRangedSetting();
    EXPECT_GE(entries.size(), 90u);  // the table is not silently shorter
    for (const Entry& e : entries) {
        EXPECT_LE(e.range.min, e.range.max) << e.name();
        // Its edges are accepted (the rules between settings aside: a value alone).
        EXPECT_TRUE(e.range.contains(e.range.min) && e.range.contains(e.range.max)) << e.name();
    }
}

TEST(SettingsRanges, BelowTheMinimumIsAnErrorNamingKeyValueAndRange) {
    for (const Entry& e : everyRangedSetting()) {
        const double v = below(e);
        if (e.range.also && v == *e.range.also)
            continue;
        const std::string error = errorOf(e, valueIn(e.shape, v));
        EXPECT_NE(error.find(e.name()), std::string::npos) << e.name() << ": " << error;
        EXPECT_NE(error.find(rangeText(e.range)), std::string::npos) << e.name() << ": " << error;
    }
}

TEST(SettingsRanges, AboveTheMaximumIsAnErrorNamingKeyValueAndRange) {
    for (const Entry& e : everyRangedSetting()) {
        const double v = above(e);
        if (e.shape != Shape::Number && v > 1.8e19)
            continue;  // no whole number above a 64-bit field's largest value to write
        const std::string error = errorOf(e, valueIn(e.shape, v));
        EXPECT_NE(error.find(e.name()), std::string::npos) << e.name() << ": " << error;
        EXPECT_NE(error.find(rangeText(e.range)), std::string::npos) << e.name() << ": " << error;
    }
}

// Widgets take their limits from findSettingRange: its range is the one the check enforces.
TEST(SettingsRanges, TheLookedUpRangeIsTheRangeTheCheckEnforces) {
    const std::optional<SettingRange> scale = findSettingRange("source.um_per_px");
    ASSERT_TRUE(scale.has_value());
    EXPECT_EQ(scale->unit, "um/px");
    PipelineSettings settings;
    settings.source.um_per_px = scale->min;
    EXPECT_TRUE(validateSettings(settings).ok());
    settings.source.um_per_px = scale->min * 0.5;
    const Result<void> below = validateSettings(settings);
    ASSERT_FALSE(below.ok());
    EXPECT_NE(below.error().message.find("source.um_per_px"), std::string::npos);

    EXPECT_FALSE(findSettingRange("source.spec").has_value()) << "text has no range";
    EXPECT_FALSE(findSettingRange("source.um_per").has_value());
    EXPECT_FALSE(findSettingRange("simulation").has_value());
    EXPECT_FALSE(findSettingRange("").has_value());
    ASSERT_TRUE(findSettingRange("simulation.um_per_px").has_value());
}

TEST(SettingsRanges, TheWrongTypeIsAnErrorNamingTheKey) {
    for (const Entry& e : everyRangedSetting()) {
        const std::string error = errorOf(e, "12");
        EXPECT_NE(error.find(e.name()), std::string::npos) << e.name() << ": " << error;
    }
}

// Sets one ranged setting to NaN (JSON cannot say NaN, but the GUI and code can).
struct NanSetter {
    std::string section_wanted, key_wanted, current;
    bool set{false};
    void section(std::string_view name) { current = std::string(name); }
    template <class T>
    void operator()(const char*, T&) {}
    template <class T>
    void operator()(const char* key, T& value, const SettingRange&) {
        if (current == section_wanted && key == key_wanted)
            set = setNan(value);
    }
    template <class T>
    static bool setNan(T& value) {
        constexpr double nan = std::numeric_limits<double>::quiet_NaN();
        if constexpr (std::is_floating_point_v<T>) {
            value = nan;
            return true;
        } else if constexpr (std::is_same_v<T, std::optional<double>>) {
            value = nan;
            return true;
        } else if constexpr (std::is_same_v<T, std::optional<LabVec_um>>) {
            value = LabVec_um{nan, nan};
            return true;
        } else if constexpr (std::is_same_v<T, CoilCurrents_A>) {
            value[2] = nan;
            return true;
        }
        return false;  // whole numbers have no NaN
    }
};

TEST(SettingsRanges, NaNIsAnErrorNamingTheKey) {
    int checked = 0;
    for (const Entry& e : everyRangedSetting()) {
        PipelineSettings s;
        NanSetter setter{e.section, e.key, "", false};
        visitSettings(setter, s);
        if (!setter.set)
            continue;
        ++checked;
        const Result<void> valid = validateSettings(s);
        ASSERT_FALSE(valid.ok()) << e.name() << " = NaN was accepted";
        EXPECT_NE(valid.error().message.find(e.name()), std::string::npos)
            << e.name() << ": " << valid.error().message;
    }
    EXPECT_GE(checked, 70);
}

TEST(SettingsRanges, RulesThatTieSettingsTogether) {
    const auto error = [](const std::string& text) {
        const Result<PipelineSettings> s = settingsFromJson(text);
        return s ? std::string("(accepted)") : s.error().message;
    };
    // 10^7 integration steps per frame, each value in its range.
    EXPECT_NE(error(R"({"simulation": {"fps": 0.1, "internal_step_s": 1e-6}})")
                  .find("simulation.internal_step_s"),
              std::string::npos);
    // 10^5 steps per frame, each checking 2001 * 2002 / 2 particle pairs.
    EXPECT_NE(error(R"({"simulation": {"fps": 1, "internal_step_s": 1e-5,
                                        "distractor_count": 1000, "debris_count": 1000}})")
                  .find("simulation.distractor_count"),
              std::string::npos);
    EXPECT_TRUE(settingsFromJson(R"({"simulation": {"distractor_count": 1000,
                                                    "debris_count": 1000}})")
                    .ok());
    // 200 um at 0.05 um/px is 4000 px across.
    EXPECT_NE(error(R"({"simulation": {"um_per_px": 0.05}, "detector": {"diameter_um": 200}})")
                  .find("detector.diameter_um"),
              std::string::npos);
    EXPECT_NE(error(R"({"simulation": {"start_position_um": [5000, 10]}})")
                  .find("simulation.start_position_um"),
              std::string::npos);
    EXPECT_NE(error(R"({"control": {"adaptive_window_min_s": 2, "adaptive_window_max_s": 1}})")
                  .find("control.adaptive_window_min_s"),
              std::string::npos);
    EXPECT_NE(error(R"({"tracking": {"roi_size_um": 5000}})").find("tracking.roi_size_um"),
              std::string::npos);
    // A key of an earlier version says what it is now called.
    EXPECT_NE(error(R"({"control": {"adaptive_n_max": 45}})")
                  .find("control.adaptive_n_max: unknown key (now control.adaptive_window_max_s"),
              std::string::npos);
}

TEST(SettingsRanges, VersionsOtherThanThisBuildsAndWrappingSeedsAreRefused) {
    for (const char* text :
         {R"({"microsteer_settings_version": 99})", R"({"microsteer_settings_version": "1"})",
          R"({"microsteer_settings_version": 0})"}) {
        const Result<PipelineSettings> s = settingsFromJson(text);
        ASSERT_FALSE(s.ok()) << text;
        EXPECT_NE(s.error().message.find("microsteer_settings_version"), std::string::npos);
    }
    EXPECT_TRUE(settingsFromJson(R"({"microsteer_settings_version": 1})").ok());
    const Result<PipelineSettings> seed = settingsFromJson(R"({"simulation": {"seed": -1}})");
    ASSERT_FALSE(seed.ok());
    EXPECT_NE(seed.error().message.find("simulation.seed is -1"), std::string::npos)
        << seed.error().message;
}

TEST(SettingsRanges, DeviceSpecsAreCheckedBeforeAnythingOpens) {
    for (const char* spec : {"", "nonsense", "file:", "images:", "opencv:", "replay:"}) {
        PipelineSettings s;
        s.source.spec = spec;
        const Result<void> valid = validateSettings(s);
        ASSERT_FALSE(valid.ok()) << "'" << spec << "'";
        EXPECT_NE(valid.error().message.find("source.spec"), std::string::npos)
            << valid.error().message;
    }
    for (const char* spec : {"", "nonsense", "tty:", "usb:zz", "usb:2341"}) {
        PipelineSettings s;
        s.coils.spec = spec;
        const Result<void> valid = validateSettings(s);
        ASSERT_FALSE(valid.ok()) << "'" << spec << "'";
        EXPECT_NE(valid.error().message.find("coils.spec"), std::string::npos)
            << valid.error().message;
    }
    PipelineSettings s;
    s.coils.protocol = "v2";
    EXPECT_FALSE(validateSettings(s).ok());
    for (const char* spec :
         {"sim", "file:a.avi", "images:f/%04d.png", "genicam:", "opencv:0", "replay:run-raw.mkv"}) {
        PipelineSettings good;
        good.source.spec = spec;
        EXPECT_TRUE(validateSettings(good).ok()) << spec;
    }
    PipelineSettings usb;
    usb.coils.spec = "usb:2341:0043";
    EXPECT_TRUE(validateSettings(usb).ok()) << validateSettings(usb).error().message;
}

TEST(SettingsRanges, AnEndlessFileIsRefusedUnreadBeyondItsBound) {
    const Result<PipelineSettings> s = settingsFromJsonFile("/dev/zero");
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("/dev/zero"), std::string::npos) << s.error().message;
    EXPECT_NE(s.error().message.find("larger than"), std::string::npos) << s.error().message;
}

// docs/settings.md holds the generated table between two markers; regenerate it with
// `microsteer-cli settings-table` when a range changes.
TEST(SettingsRanges, TheDocumentedTableIsTheTableInCode) {
    std::ifstream in(std::string(MICROSTEER_SOURCE_DIR) + "/docs/settings.md");
    ASSERT_TRUE(in) << "docs/settings.md is missing";
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const std::string begin = "<!-- settings-table begin -->\n";
    const std::string end = "<!-- settings-table end -->";
    const auto a = doc.find(begin);
    const auto b = doc.find(end);
    ASSERT_NE(a, std::string::npos);
    ASSERT_NE(b, std::string::npos);
    EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), settingsRangeTableMarkdown())
        << "docs/settings.md is out of date: run microsteer-cli settings-table";
}

}  // namespace
}  // namespace microsteer::pipeline
