#include "ClosedLoopPort.h"

#include <chrono>
#include <utility>

#include "microsteer/pipeline/FieldCommanderFactory.h"
#include "microsteer/pipeline/StartupTracking.h"
#include "microsteer/sim/World.h"

namespace microsteer::ui {
namespace {

std::string specOf(pipeline::DeviceRole role, const pipeline::PipelineSettings& s) {
    switch (role) {
        case pipeline::DeviceRole::SimulatedWorld:
            return "sim";
        case pipeline::DeviceRole::Source:
            return s.source.spec;
        case pipeline::DeviceRole::Coils:
            return s.coils.spec;
    }
    return {};
}

std::string stepText(pipeline::DeviceRole role, const pipeline::PipelineSettings& s) {
    if (role == pipeline::DeviceRole::SimulatedWorld)
        return "creating the simulated world";
    return std::string("opening the ") + pipeline::toString(role) + " " + specOf(role, s);
}

// Waits until nobody else holds `loop` (the GUI copies the pointer only for the length of one
// call), so that its destructor, which closes the devices, runs here and not on the GUI thread.
void releaseHere(std::shared_ptr<pipeline::ClosedLoop>& loop) {
    while (loop && loop.use_count() > 1)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    loop.reset();
}

}  // namespace

ClosedLoopPort::ClosedLoopPort(DeviceOpener opener)
    : opener_(opener
                  ? std::move(opener)
                  : DeviceOpener([events = events_](const pipeline::PipelineSettings& s,
                                                    const pipeline::DeviceOpenObserver& observer) {
                        return pipeline::openDevices(s, observer, events);
                    })) {
    worker_ = std::jthread([this](std::stop_token stop) { work(stop); });
}

std::unique_ptr<ClosedLoopPort> ClosedLoopPort::stopped(const pipeline::PipelineSettings& settings,
                                                        DeviceOpener opener) {
    std::unique_ptr<ClosedLoopPort> port(new ClosedLoopPort(std::move(opener)));
    port->settings_ = settings;
    port->state_.source_spec = settings.source.spec;
    port->state_.coil_spec = settings.coils.spec;
    return port;
}

std::unique_ptr<ClosedLoopPort> ClosedLoopPort::start(pipeline::Devices devices,
                                                      const pipeline::PipelineSettings& settings) {
    std::unique_ptr<ClosedLoopPort> port = stopped(settings);
    std::shared_ptr<sim::World> world = devices.world;
    std::shared_ptr<pipeline::ClosedLoop> loop = port->makeLoop(std::move(devices), settings);
    const std::lock_guard lock(port->mutex_);
    port->loop_ = std::move(loop);
    port->world_ = std::move(world);
    port->state_.loop = PortState::Loop::Running;
    port->changed();
    return port;
}

ClosedLoopPort::~ClosedLoopPort() {
    stop();
    worker_.request_stop();
    work_changed_.notify_all();
}

std::shared_ptr<pipeline::ClosedLoop> ClosedLoopPort::current() const {
    const std::lock_guard lock(mutex_);
    return loop_;
}

pipeline::ClosedLoop* ClosedLoopPort::loop() {
    return current().get();
}

std::shared_ptr<const pipeline::LoopSnapshot> ClosedLoopPort::latestSnapshot() const {
    if (const std::shared_ptr<pipeline::ClosedLoop> loop = current()) {
        if (auto s = loop->latestSnapshot())
            return s;
    }
    const std::lock_guard lock(mutex_);
    return last_snapshot_;
}

PortState ClosedLoopPort::state() const {
    const std::shared_ptr<pipeline::ClosedLoop> loop = current();
    const bool has_first = loop && loop->latestSnapshot() != nullptr;
    const std::lock_guard lock(mutex_);
    PortState s = state_;
    s.has_first_snapshot = has_first && loop == loop_;
    return s;
}

// A command the loop's queue refuses (full: no frame has reached the loop for a while) is
// said in the event log, which the window shows; the loop itself never waits for the GUI.
void ClosedLoopPort::post(pipeline::LoopCommand command) {
    if (const std::shared_ptr<pipeline::ClosedLoop> loop = current())
        postTo(*loop, std::move(command));
}

void ClosedLoopPort::postTo(pipeline::ClosedLoop& loop, pipeline::LoopCommand command) {
    if (Result<void> posted = loop.post(std::move(command)); !posted)
        events_->append("loop", "command refused", EventSeverity::Warning, posted.error().message);
}

void ClosedLoopPort::selectRobotAt(PixelVec point_px, double radius_px) {
    post(pipeline::SelectRobotAt{point_px, radius_px});
}
void ClosedLoopPort::clearSelection() {
    post(pipeline::ClearSelection{});
}
void ClosedLoopPort::setTarget(LabVec_um target_um) {
    post(pipeline::SetTarget{target_um});
}
void ClosedLoopPort::setPath(std::vector<LabVec_um> path_um) {
    post(pipeline::SetPath{std::move(path_um)});
}
void ClosedLoopPort::clearGoal() {
    post(pipeline::ClearGoal{});
}
void ClosedLoopPort::arm() {
    post(pipeline::Arm{});
}
void ClosedLoopPort::disarm() {
    post(pipeline::Disarm{});
}

void ClosedLoopPort::emergencyStop() noexcept {
    // No allocation, no device wait: a pointer copy under the lock, then the loop's own stop.
    std::shared_ptr<pipeline::ClosedLoop> loop;
    {
        const std::lock_guard lock(mutex_);
        loop = loop_;
    }
    if (loop)
        loop->emergencyStop();
}

pipeline::PipelineSettings ClosedLoopPort::settings() const {
    const std::lock_guard lock(mutex_);
    return settings_;
}

void ClosedLoopPort::applyControllerSettings(const control::ControllerSettings& settings) {
    {
        const std::lock_guard lock(mutex_);
        settings_.control = settings;
    }
    post(pipeline::UpdateControllerSettings{settings});
}

void ClosedLoopPort::applyFieldMode(const pipeline::FieldModeSettings& settings,
                                    std::shared_ptr<const pipeline::FieldScript> script) {
    {
        const std::lock_guard lock(mutex_);
        settings_.field = settings;
        field_script_ = script;
    }
    post(pipeline::SetFieldMode{settings, std::move(script)});
}

void ClosedLoopPort::applyTrackingSettings(const pipeline::TrackingSettings& settings) {
    {
        const std::lock_guard lock(mutex_);
        settings_.tracking = settings;
    }
    post(pipeline::UpdateTrackingSettings{settings});
}

void ClosedLoopPort::calibrateFrame(const pipeline::FrameCalibrationSettings& settings) {
    post(pipeline::Arm{});
    post(pipeline::CalibrateFrame{settings});
}

void ClosedLoopPort::applyCameraToCoilFrame(double rotation_deg, bool mirror) {
    {
        const std::lock_guard lock(mutex_);
        settings_.coils.camera_rotation_deg = rotation_deg;
        settings_.coils.camera_mirror = mirror;
    }
    post(pipeline::SetCameraToCoilFrame{rotation_deg, mirror});
}

std::string ClosedLoopPort::startupReport() const {
    const std::lock_guard lock(mutex_);
    return startup_report_;
}

bool ClosedLoopPort::resetSimulatedRobot() {
    std::shared_ptr<sim::World> world;
    {
        const std::lock_guard lock(mutex_);
        world = world_;
    }
    if (!world)
        return false;
    // The robot jumps: whatever was tracked and steered is no longer where it was.
    disarm();
    clearSelection();
    world->resetRobot();
    return true;
}

void ClosedLoopPort::enqueue(Job job) {
    {
        const std::lock_guard lock(mutex_);
        job.id = next_job_id_++;
        if (job.kind == Job::Kind::Restart) {
            settings_ = job.settings;
            state_.source_spec = job.settings.source.spec;
            state_.coil_spec = job.settings.coils.spec;
        }
        state_.cancelled = false;
        if (state_.busy && state_.busy->abandoned)
            state_.busy->text = "waiting for an abandoned device to answer";
        else if (!state_.busy)
            state_.busy = DeviceStep{
                job.kind == Job::Kind::Stop ? "stopping the loop" : "waiting to open the devices",
                SteadyClock::now(), false};
        jobs_.push_back(std::move(job));
        changed();
    }
    work_changed_.notify_all();
}

void ClosedLoopPort::restart(const pipeline::PipelineSettings& settings) {
    enqueue(Job{Job::Kind::Restart, settings, 0});
}

void ClosedLoopPort::requestStop() {
    enqueue(Job{Job::Kind::Stop, {}, 0});
}

void ClosedLoopPort::cancelRestart() {
    const std::lock_guard lock(mutex_);
    if (!working_ && jobs_.empty())
        return;
    cancelled_below_ = next_job_id_;
    jobs_.clear();
    state_.cancelled = true;
    if (state_.loop != PortState::Loop::Running || !loop_)
        state_.loop = PortState::Loop::Stopped;
    if (working_ && state_.busy)
        state_.busy->abandoned = true;
    else
        state_.busy.reset();
    changed();
}

bool ClosedLoopPort::cancelled(std::uint64_t job_id) const {
    return job_id < cancelled_below_;
}

void ClosedLoopPort::changed() {
    ++state_.revision;
}

void ClosedLoopPort::setBusy(std::optional<DeviceStep> step) {
    const std::lock_guard lock(mutex_);
    const bool abandoned = state_.busy && state_.busy->abandoned;
    state_.busy = std::move(step);
    if (state_.busy && abandoned)
        state_.busy->abandoned = true;
    changed();
}

void ClosedLoopPort::work(std::stop_token stop) {
    while (true) {
        Job job;
        {
            std::unique_lock lock(mutex_);
            working_ = false;
            if (jobs_.empty() && state_.busy) {
                state_.busy.reset();
                changed();
            }
            work_changed_.notify_all();
            work_changed_.wait(lock, [&] { return stop.stop_requested() || !jobs_.empty(); });
            if (stop.stop_requested())
                return;
            job = std::move(jobs_.front());
            jobs_.pop_front();
            working_ = true;
            // A new request after an abandoned one: the abandoned device has answered.
            if (state_.busy && state_.busy->abandoned && !cancelled(job.id))
                state_.busy->abandoned = false;
        }
        if (job.kind == Job::Kind::Stop) {
            setBusy(DeviceStep{"stopping the loop", SteadyClock::now(), false});
            stopAndClose();
            const std::lock_guard lock(mutex_);
            state_.loop = PortState::Loop::Stopped;
            changed();
        } else {
            runRestart(job);
        }
    }
}

void ClosedLoopPort::stopAndClose() {
    std::shared_ptr<pipeline::ClosedLoop> old;
    {
        const std::lock_guard lock(mutex_);
        old = std::move(loop_);
        world_.reset();
    }
    if (!old)
        return;
    old->stop();  // coils to zero, threads joined
    if (auto last = old->latestSnapshot()) {
        const std::lock_guard lock(mutex_);
        last_snapshot_ = std::move(last);
    }
    releaseHere(old);  // the devices close here
}

void ClosedLoopPort::runRestart(const Job& job) {
    const pipeline::PipelineSettings& s = job.settings;
    setBusy(DeviceStep{"stopping the loop (coils to zero)", SteadyClock::now(), false});
    stopAndClose();
    const auto fail = [&](pipeline::DeviceRole role, const std::string& message) {
        const std::lock_guard lock(mutex_);
        if (cancelled(job.id))
            return;
        state_.loop = PortState::Loop::Failed;
        state_.failure = DeviceFailure{role, specOf(role, s), message};
        changed();
    };
    {
        const std::lock_guard lock(mutex_);
        if (cancelled(job.id))
            return;
        state_.loop = PortState::Loop::Stopped;
        state_.failure.reset();
        changed();
    }
    // The loop cannot start without a field commander: refuse bad limits or a bad calibration
    // file here, as the coils' error, before any device is opened.
    if (auto commander = pipeline::makeFieldCommander(s.coils); !commander) {
        events_->append(pipeline::deviceLabel(pipeline::DeviceRole::Coils, s), "configure",
                        EventSeverity::Fault, commander.error().message);
        fail(pipeline::DeviceRole::Coils, commander.error().message);
        return;
    }
    pipeline::DeviceRole opening = pipeline::DeviceRole::Source;
    Result<pipeline::Devices> devices = opener_(s, [&](pipeline::DeviceRole role) {
        opening = role;
        setBusy(DeviceStep{stepText(role, s), SteadyClock::now(), false});
    });
    if (!devices) {
        fail(opening, devices.error().message);
        return;
    }
    {
        const std::lock_guard lock(mutex_);
        if (cancelled(job.id))
            return;  // `devices` closes here, on the worker
    }
    setBusy(DeviceStep{"starting the loop", SteadyClock::now(), false});
    // A source without detector settings chosen for it starts with settings estimated from its
    // first frame; settings() then shows them (the Tracking panel), startupReport() says why.
    pipeline::PipelineSettings started = s;
    pipeline::StartupTracking startup = pipeline::startupTracking(started, devices.value());
    started.tracking = std::move(startup.tracking);
    std::shared_ptr<sim::World> world = devices.value().world;
    std::shared_ptr<pipeline::ClosedLoop> loop = makeLoop(std::move(devices.value()), started);
    {
        const std::lock_guard lock(mutex_);
        if (!cancelled(job.id)) {
            loop_ = std::move(loop);
            world_ = std::move(world);
            // The loop started in the field mode of its settings; a script is not a setting.
            postTo(*loop_, pipeline::SetFieldMode{settings_.field, field_script_});
            settings_.tracking = started.tracking;
            startup_report_ = std::move(startup.report);
            state_.loop = PortState::Loop::Running;
            changed();
            return;
        }
    }
    loop->stop();  // cancelled while it started: it never becomes the port's loop
    releaseHere(loop);
}

std::shared_ptr<pipeline::ClosedLoop> ClosedLoopPort::makeLoop(
    pipeline::Devices devices, const pipeline::PipelineSettings& settings) {
    // Devices a test opened (or a custom opener) come with their own log: its events join the
    // session's, in their order, and the loop logs into the session's from here on.
    if (devices.events && devices.events != events_) {
        for (const DeviceEvent& e : devices.events->readAfter(0, devices.events->capacity()))
            events_->append(e);
    }
    devices.events = events_;
    auto loop = std::make_shared<pipeline::ClosedLoop>(std::move(devices), settings);
    loop->setFrameObserver(
        [tap = tap_](const std::shared_ptr<const pipeline::LoopSnapshot>& snapshot) {
            if (snapshot)
                tap->observe(*snapshot);
        });
    loop->start();
    return loop;
}

void ClosedLoopPort::waitUntilIdle() {
    std::unique_lock lock(mutex_);
    work_changed_.wait(lock, [&] { return !working_ && jobs_.empty(); });
}

void ClosedLoopPort::stop() {
    {
        const std::lock_guard lock(mutex_);
        cancelled_below_ = next_job_id_;
        jobs_.clear();
    }
    // A device still opening is waited for here: the session is ending.
    waitUntilIdle();
    // The stopped loop stays (tests look at it); its devices close with the port.
    if (const std::shared_ptr<pipeline::ClosedLoop> loop = current()) {
        loop->stop();
        if (auto last = loop->latestSnapshot()) {
            const std::lock_guard lock(mutex_);
            last_snapshot_ = std::move(last);
        }
    }
    const std::lock_guard lock(mutex_);
    if (state_.loop == PortState::Loop::Running) {
        state_.loop = PortState::Loop::Stopped;
        changed();
    }
}

}  // namespace microsteer::ui
