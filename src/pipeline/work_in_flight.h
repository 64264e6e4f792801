// What makes destroying a resource safe while a pipeline may still use it: every pipeline's
// submission is registered here, and destroying, moving or reallocating an Image or a Texture
// first waits for the work every pipeline was given (recorded draws are started, then waited
// for). The check costs one atomic load while no pipeline has work.
#pragma once

#include <atomic>

namespace tessera::detail {

class Submission;

// Pipelines with recorded or running work (the fast path's test).
extern std::atomic<int> g_busy_submissions;

void register_submission(Submission* submission);
void unregister_submission(Submission* submission);

// Marks the calling thread as one that runs pipeline work (a shader may create and destroy
// images): resources it destroys do not wait, which would wait for itself.
class PipelineWorkScope {
  public:
    PipelineWorkScope();
    ~PipelineWorkScope();
    PipelineWorkScope(const PipelineWorkScope&) = delete;
    PipelineWorkScope& operator=(const PipelineWorkScope&) = delete;
};

void wait_for_registered_work();

// Called by ColorImage, DepthImage and Texture before their storage is freed or moved away.
inline void wait_for_work_in_flight() {
    if (g_busy_submissions.load(std::memory_order_acquire) != 0) wait_for_registered_work();
}

}  // namespace tessera::detail
