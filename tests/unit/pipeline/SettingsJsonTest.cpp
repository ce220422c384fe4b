#include "microsteer/pipeline/SettingsJson.h"

#include <gtest/gtest.h>

namespace microsteer::pipeline {
namespace {

TEST(SettingsJson, RoundTripsEveryChangedValue) {
    PipelineSettings s;
    s.source.spec = "file:run.avi";
    s.source.um_per_px = 0.5;
    s.simulation.seed = 42;
    s.simulation.offset_deg = 33.0;
    s.simulation.start_position_um = LabVec_um{10.0, 20.0};
    s.tracking.detector.polarity = vision::Polarity::Bright;
    s.tracking.detector.threshold = 12.5;
    s.control.mode = control::ControllerMode::Paper;
    s.control.node_spacing_um = 11.0;
    s.control.end_of_path = control::EndOfPath::Stop;
    s.coils.spec = "tty:/dev/ttyACM0";
    s.coils.limits.max_abs_A[3] = 1.25;
    s.tracking.roi_size_um = 30.0;
    s.source.play_at_frame_rate = true;
    s.loop.realtime_priority = false;
    s.loop.loop_priority = 42;

    const Result<PipelineSettings> back = settingsFromJson(toJson(s));
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->source.spec, "file:run.avi");
    EXPECT_EQ(back->source.um_per_px, 0.5);
    EXPECT_EQ(back->simulation.seed, 42u);
    ASSERT_TRUE(back->simulation.offset_deg);
    EXPECT_EQ(*back->simulation.offset_deg, 33.0);
    ASSERT_TRUE(back->simulation.start_position_um);
    EXPECT_EQ(back->simulation.start_position_um->y, 20.0);
    EXPECT_EQ(back->tracking.detector.polarity, vision::Polarity::Bright);
    EXPECT_EQ(back->tracking.detector.threshold, 12.5);
    EXPECT_EQ(back->control.mode, control::ControllerMode::Paper);
    EXPECT_EQ(back->control.node_spacing_um, 11.0);
    EXPECT_EQ(back->control.end_of_path, control::EndOfPath::Stop);
    EXPECT_EQ(back->coils.spec, "tty:/dev/ttyACM0");
    EXPECT_EQ(back->coils.limits.max_abs_A[3], 1.25);
    EXPECT_TRUE(back->source.play_at_frame_rate);
    ASSERT_TRUE(back->tracking.roi_size_um);
    EXPECT_EQ(*back->tracking.roi_size_um, 30.0);
    EXPECT_FALSE(back->loop.realtime_priority);
    EXPECT_EQ(back->loop.loop_priority, 42);
}

TEST(SettingsJson, AbsentKeysKeepTheDefaults) {
    const Result<PipelineSettings> s =
        settingsFromJson(R"({"control": {"field_magnitude_mT": 2.0}})");
    ASSERT_TRUE(s.ok()) << s.error().message;
    EXPECT_EQ(s->control.field_magnitude_mT, 2.0);
    EXPECT_EQ(s->source.spec, "sim");
    EXPECT_EQ(s->control.mode, control::ControllerMode::Adaptive);
}

TEST(SettingsJson, EveryControllerModeIsSelectable) {
    for (control::ControllerMode mode :
         {control::ControllerMode::Paper, control::ControllerMode::PaperAsCoded,
          control::ControllerMode::Adaptive}) {
        const std::string text =
            std::string(R"({"control": {"mode": ")") + control::toString(mode) + "\"}}";
        const Result<PipelineSettings> s = settingsFromJson(text);
        ASSERT_TRUE(s.ok()) << text;
        EXPECT_EQ(s->control.mode, mode);
    }
}

TEST(SettingsJson, ErrorsNameTheOffendingKey) {
    auto error_of = [](const std::string& text) {
        const Result<PipelineSettings> s = settingsFromJson(text);
        EXPECT_FALSE(s.ok()) << text;
        return s.ok() ? std::string() : s.error().message;
    };
    EXPECT_NE(
        error_of(R"({"control": {"field_magnitud_mT": 2.0}})").find("control.field_magnitud_mT"),
        std::string::npos);
    EXPECT_NE(error_of(R"({"control": {"mode": "fast"}})").find("paper, paper-as-coded, adaptive"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"simulation": {"fps": "thirty"}})").find("simulation.fps"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"camera": {}})").find("unknown section"), std::string::npos);
    EXPECT_NE(error_of("{not json").find("JSON"), std::string::npos);
    EXPECT_NE(error_of(R"({"coils": {"max_abs_A": [1, 2]}})").find("coils.max_abs_A"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"loop": {"realtime_priority": 1}})").find("loop.realtime_priority"),
              std::string::npos);
    // 4.7 um robots: 5 um cannot hold one and its gate.
    EXPECT_NE(error_of(R"({"tracking": {"roi_size_um": 5.0}})").find("tracking.roi_size_um"),
              std::string::npos);
    // The capture thread runs one below the loop thread, so 1 leaves it nowhere to go.
    EXPECT_NE(error_of(R"({"loop": {"loop_priority": 1}})").find("loop.loop_priority"),
              std::string::npos);
}

TEST(SettingsJson, GenicamRequestsRoundTripAndUnsetStaysUnset) {
    PipelineSettings s;
    s.source.spec = "genicam:fake";
    s.source.genicam.exposure_us = 2500.0;
    s.source.genicam.roi = camera::GenicamRoi{16, 8, 320, 240};
    const Result<PipelineSettings> back = settingsFromJson(toJson(s));
    ASSERT_TRUE(back.ok()) << back.error().message;
    ASSERT_TRUE(back->source.genicam.exposure_us);
    EXPECT_EQ(*back->source.genicam.exposure_us, 2500.0);
    ASSERT_TRUE(back->source.genicam.roi);
    EXPECT_EQ(*back->source.genicam.roi, (camera::GenicamRoi{16, 8, 320, 240}));
    // Unset means "the camera's own value": it must not come back as 0 dB.
    EXPECT_FALSE(back->source.genicam.gain_dB);
    EXPECT_FALSE(back->source.genicam.frame_rate_fps);

    const Result<PipelineSettings> bad =
        settingsFromJson(R"({"source": {"genicam_roi_px": [0, 0, 64]}})");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("source.genicam_roi_px"), std::string::npos);
}

TEST(SettingsJson, AMissingFileIsNamed) {
    const Result<PipelineSettings> s = settingsFromJsonFile("/nonexistent/settings.json");
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.error().message.find("/nonexistent/settings.json"), std::string::npos);
}

}  // namespace
}  // namespace microsteer::pipeline
