// microsteer-cli analyze RUN.csv [--plot out.png]: the metrics of a recorded run.

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>

#include "ArgParser.h"
#include "Commands.h"
#include "microsteer/record/RunAnalysis.h"

namespace microsteer::cli {

namespace {

std::string fixed(double v, int decimals) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

std::string orDash(const std::optional<double>& v, int decimals, const char* unit) {
    return v ? fixed(*v, decimals) + " " + unit : std::string("-");
}

}  // namespace

int analyzeCommand(const CommandArgs& args, std::ostream& out, std::ostream& err) {
    ArgParser p("analyze",
                "print the metrics of a recorded run (time to target, cross-track error, speed, "
                "offset estimate over time) from its telemetry CSV");
    p.positional("RUN.csv", "the telemetry CSV of a recording (<stem>-telemetry.csv)");
    p.option("plot", "PNG", "also write a plot of the run over time to this PNG file");
    p.option("reach-um", "UM", "the goal counts as reached within this distance", "5");
    p.option("samples", "N", "rows of the offset-estimate-over-time table", "10");
    if (!p.parse(args, out))
        return 0;
    const double reach_um = p.getDouble("reach-um");
    if (!(reach_um > 0.0))
        throw UsageError("--reach-um must be positive");
    const long long samples = p.getInt("samples");
    if (samples < 1)
        throw UsageError("--samples must be at least 1");

    const std::string path = p.get("RUN.csv");
    auto m = record::analyzeRun(path, reach_um);
    if (!m) {
        err << "microsteer-cli analyze: " << m.error().message << "\n";
        return 1;
    }
    out << "run               " << path << "\n"
        << "rows              " << m->rows << " (" << m->tracked_rows
        << " with the robot tracked)\n"
        << "duration          " << fixed(m->duration_s, 2) << " s\n"
        << "time to target    "
        << (m->time_to_target_s
                ? fixed(*m->time_to_target_s, 2) + " s (within " + fixed(reach_um, 1) + " um)"
                : std::string("not reached (within ") + fixed(reach_um, 1) + " um)")
        << "\n"
        << "final distance    " << orDash(m->final_distance_to_goal_um, 2, "um") << "\n"
        << "cross-track error rms " << orDash(m->cross_track_rms_um, 2, "um") << ", max "
        << orDash(m->cross_track_max_um, 2, "um") << "\n"
        << "speed             mean " << orDash(m->speed_mean_um_s, 2, "um/s") << ", max "
        << orDash(m->speed_max_um_s, 2, "um/s") << "\n"
        << "path length       " << fixed(m->path_length_um, 1) << " um\n"
        << "offset estimate   final " << orDash(m->offset_final_deg, 1, "deg") << ", confidence "
        << orDash(m->offset_final_confidence, 2, "") << "\n";
    if (m->rows > 0) {
        out << "\noffset estimate over time\n  t_s      offset_deg  confidence\n";
        const auto& s = m->series;
        const std::size_t n = s.t_s.size();
        const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(samples), n);
        for (std::size_t i = 0; i < k; ++i) {
            const std::size_t r = k == 1 ? n - 1 : i * (n - 1) / (k - 1);
            out << "  " << fixed(s.t_s[r], 2) << "  "
                << (std::isfinite(s.offset_deg[r]) ? fixed(s.offset_deg[r], 1) : "-") << "  "
                << (std::isfinite(s.offset_confidence[r]) ? fixed(s.offset_confidence[r], 2) : "-")
                << "\n";
        }
    }
    if (const auto plot = p.find("plot")) {
        if (auto r = record::plotRun(*m, *plot); !r) {
            err << "microsteer-cli analyze: " << r.error().message << "\n";
            return 1;
        }
        out << "\nplot written to " << *plot << "\n";
    }
    return 0;
}

}  // namespace microsteer::cli
