#pragma once
// A persistent worker thread for the detector's second row band: started once, it waits for a
// job, runs it and waits again, so a frame costs a hand-over (a mutex and a condition
// variable: no allocation), never a thread creation. One job at a time; start() and wait()
// come in pairs from one caller thread.

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace microsteer::vision {

class BandWorker {
  public:
    using Job = void (*)(void* context);

    BandWorker();
    ~BandWorker();
    BandWorker(const BandWorker&) = delete;
    BandWorker& operator=(const BandWorker&) = delete;

    // Runs job(context) on the worker; returns at once.
    void start(Job job, void* context);
    // Returns when the job has run; rethrows what it threw.
    void wait();

  private:
    void loop();

    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable finished_;
    Job job_{nullptr};
    void* context_{nullptr};
    bool pending_{false};
    bool quit_{false};
    std::exception_ptr failure_;
    std::thread thread_;  // last: it starts once everything above exists
};

}  // namespace microsteer::vision
