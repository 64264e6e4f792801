// The registry of pipelines' submissions that resources wait on before their storage goes away.
#include "pipeline/work_in_flight.h"

#include <algorithm>
#include <mutex>
#include <vector>

#include "pipeline/submission.h"
#include "threads/thread_pool.h"

namespace tessera::detail {

std::atomic<int> g_busy_submissions{0};

namespace {

// Never destroyed, so that a pipeline held by a static object can unregister at exit whatever
// the order of static destruction (a static map made empty before the first pipeline existed
// outlived a destroyed registry: ASan's run of the fuzz replays).
std::mutex& registry_mutex() {
    static std::mutex* m = new std::mutex;
    return *m;
}
std::vector<Submission*>& registry() {
    static std::vector<Submission*>* r = new std::vector<Submission*>;
    return *r;
}
thread_local int t_work_scopes = 0;

}  // namespace

void register_submission(Submission* submission) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    registry().push_back(submission);
}

void unregister_submission(Submission* submission) {
    std::lock_guard<std::mutex> lock(registry_mutex());
    std::vector<Submission*>& r = registry();
    r.erase(std::remove(r.begin(), r.end(), submission), r.end());
}

PipelineWorkScope::PipelineWorkScope() { ++t_work_scopes; }
PipelineWorkScope::~PipelineWorkScope() { --t_work_scopes; }

void wait_for_registered_work() {
    if (t_work_scopes != 0 || ThreadPool::on_worker_thread()) return;
    // A submission unregisters under this lock, so none is destroyed while it is waited for;
    // a submission takes this lock only when it is created or destroyed, never while holding
    // its own, so the two locks are always taken in this order.
    std::lock_guard<std::mutex> lock(registry_mutex());
    for (Submission* s : registry()) s->drain();
}

}  // namespace tessera::detail
