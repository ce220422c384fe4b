#include "microsteer/record/TelemetryCsv.h"

#include <charconv>
#include <cmath>
#include <numbers>

namespace microsteer::record {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

void cell(std::string& line, double v) {
    line.push_back(',');
    if (!std::isfinite(v))
        return;  // empty cell: pandas reads NaN
    char buf[32];
    // %.9g keeps micrometres and amperes well below their noise while staying short.
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 9);
    line.append(buf, r.ptr);
}

void cell(std::string& line, long long v) {
    line.push_back(',');
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    line.append(buf, r.ptr);
}

void cell(std::string& line, std::string_view text) {
    line.push_back(',');
    for (char c : text)
        line.push_back(c == ',' || c == '\n' ? ';' : c);
}

void emptyCells(std::string& line, int n) {
    line.append(static_cast<std::size_t>(n), ',');
}

}  // namespace

std::string telemetryCsvHeader(bool ground_truth) {
    std::string h =
        "frame,video_frame,video_written,t_s,robot_id,track_state,x_um,y_um,x_px,y_px,vx_um_s,vy_"
        "um_s,"
        "bx_mT,by_mT,bz_mT";
    for (int i = 1; i <= 6; ++i)
        h += ",i" + std::to_string(i) + "_cmd_A";
    for (int i = 1; i <= 6; ++i)
        h += ",i" + std::to_string(i) + "_meas_A";
    h += ",target_x_um,target_y_um,node_index,node_count,distance_to_goal_um,mode,phase,armed,"
         "field_on,field_off_reason,offset_deg,offset_confidence,heading_snr,latency_ms,"
         "field_mode,rolling_alpha_deg,rolling_frequency_Hz,field_rendering";
    if (ground_truth)
        h += ",truth_x_um,truth_y_um,truth_heading_deg,truth_offset_deg";
    h += '\n';
    return h;
}

void appendTelemetryCsvRow(const TelemetrySample& s, std::optional<std::uint64_t> video_frame,
                           bool ground_truth, std::string& line) {
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, s.frame_sequence);
    line.append(buf, r.ptr);
    if (video_frame) {
        cell(line, static_cast<long long>(*video_frame));
    } else {
        emptyCells(line, 1);
    }
    cell(line, static_cast<long long>(video_frame ? 1 : 0));
    cell(line, s.t_s);
    const bool has_robot =
        s.track_state == RobotTrackState::Tracking || s.track_state == RobotTrackState::Coasting;
    if (s.robot_id >= 0) {
        cell(line, static_cast<long long>(s.robot_id));
    } else {
        emptyCells(line, 1);
    }
    cell(line, toString(s.track_state));
    if (has_robot) {
        cell(line, s.robot_um.x);
        cell(line, s.robot_um.y);
        cell(line, s.robot_px.x);
        cell(line, s.robot_px.y);
        cell(line, s.velocity_um_s.x);
        cell(line, s.velocity_um_s.y);
    } else {
        emptyCells(line, 6);
    }
    cell(line, s.field_commanded_mT.x);
    cell(line, s.field_commanded_mT.y);
    cell(line, s.field_commanded_mT.z);
    for (double a : s.currents_commanded_A)
        cell(line, a);
    for (double a : s.currents_measured_A)
        cell(line, a);
    if (s.has_target) {
        cell(line, s.target_um.x);
        cell(line, s.target_um.y);
    } else {
        emptyCells(line, 2);
    }
    cell(line, static_cast<long long>(s.node_index));
    cell(line, static_cast<long long>(s.node_count));
    if (s.has_target) {
        cell(line, s.distance_to_goal_um);
    } else {
        emptyCells(line, 1);
    }
    cell(line, s.mode);
    cell(line, s.phase);
    cell(line, static_cast<long long>(s.armed ? 1 : 0));
    cell(line, static_cast<long long>(s.field_on ? 1 : 0));
    cell(line, toString(s.field_off_reason));
    cell(line, s.offset_estimate_rad * kDegPerRad);
    cell(line, s.offset_confidence);
    cell(line, s.heading_snr);
    cell(line, s.loop_latency_ms);
    cell(line, s.field_mode);
    if (s.rolling_frequency_Hz > 0.0) {
        cell(line, s.rolling_alpha_rad * kDegPerRad);
        cell(line, s.rolling_frequency_Hz);
    } else {
        emptyCells(line, 2);
    }
    cell(line, s.field_rendering);
    if (ground_truth) {
        if (s.has_truth) {
            cell(line, s.truth_robot_um.x);
            cell(line, s.truth_robot_um.y);
            cell(line, s.truth_heading_rad * kDegPerRad);
            cell(line, s.truth_offset_rad * kDegPerRad);
        } else {
            emptyCells(line, 4);
        }
    }
    line.push_back('\n');
}

std::string tracksCsvHeader() {
    return "frame,particle,x,y,mass,size,ecc\n";
}

}  // namespace microsteer::record
