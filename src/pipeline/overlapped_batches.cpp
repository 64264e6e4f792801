// Batches that overlap (the seed's future work: "activating multiple pipeline stages rather than
// just one, allowing threads to process back-to-back batches in parallel"). One pool run per
// run of draws (one draw, or consecutive submitted draws to one target), their batches numbered
// in order; each worker takes whatever work is ready, the oldest first:
//   - a tile of the oldest batch whose front end is done: rasterized and shaded at once, after
//     the same tile of every earlier batch (a per-tile ticket keeps the order per pixel);
//   - a front-end chunk of the next batch whose slot is free (batch k uses slot k % slots, free
//     once batch k - slots is done).
// A worker held up by another process thus delays only the tiles it holds, not a barrier.
#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <span>
#include <thread>
#include <vector>

#include "pipeline/draw_loop.h"

namespace tessera::detail {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

class OverlappedBatches {
  public:
    OverlappedBatches(PipelineContext& context, std::span<const DrawWork> draws)
        : context_(context),
          draws_(draws),
          slots_(context.slots.size()),
          chunks_(int(context.slots[0]->chunks.size())) {
        // Batches are numbered over the draws, in order.
        for (size_t d = 0; d < draws.size(); ++d) {
            first_batch_.push_back(batches_);
            batches_ += draws[d].batches;
            for (size_t k = 0; k < draws[d].batches; ++k) batch_draw_.push_back(uint32_t(d));
        }
    }

    void run_worker(WorkerState& worker) {
        try {
            for (unsigned idle = 0; finished_.load(std::memory_order_acquire) < batches_;) {
                if (failed_.load(std::memory_order_relaxed)) return;
                if (take_tile(worker) || take_chunk(worker)) {
                    idle = 0;
                    continue;
                }
                wait_a_little(idle++);
            }
        } catch (...) {
            failed_.store(true);
            throw;
        }
    }

    uint64_t tiles_active() const { return tiles_active_; }

  private:
    BatchSlot& slot(size_t batch) { return *context_.slots[batch % slots_]; }

    // Nothing ready: another worker holds what comes next. Spin briefly, then give the core
    // away (it may be the one that worker waits for).
    static void wait_a_little(unsigned idle) {
        if (idle < 256) {
            cpu_relax();
        } else {
            std::this_thread::yield();
        }
    }

    // A front-end chunk of the next batch whose slot is free.
    bool take_chunk(WorkerState& worker) {
        size_t ticket = next_chunk_.load(std::memory_order_acquire);
        size_t batch = 0;
        for (;;) {
            batch = ticket / size_t(chunks_);
            if (batch >= batches_) return false;
            if (slot(batch).holds.load(std::memory_order_acquire) != batch) return false;
            if (next_chunk_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel))
                break;
        }
        BatchSlot& s = slot(batch);
        const DrawWork& draw = draws_[batch_draw_[batch]];
        draw.front_end(batch - first_batch_[batch_draw_[batch]], int(ticket % size_t(chunks_)),
                       context_.grid, s, worker);
        if (s.chunks_done.fetch_add(1, std::memory_order_acq_rel) + 1 == chunks_) publish();
        return true;
    }

    // Batches whose front end is done, in order: each active tile gets its place in the tile's
    // sequence of batches. One worker at a time, so the sequences follow batch order whichever
    // batch's front end finished first.
    void publish() {
        std::lock_guard<std::mutex> lock(publish_mutex_);
        for (;;) {
            const size_t batch = published_.load(std::memory_order_relaxed);
            if (batch >= batches_) return;
            BatchSlot& s = slot(batch);
            if (s.holds.load(std::memory_order_acquire) != batch ||
                s.chunks_done.load(std::memory_order_acquire) != chunks_)
                return;
            const uint32_t active = s.queue.size.load(std::memory_order_acquire);
            for (uint32_t i = 0; i < active; ++i)
                s.ticket[i] = context_.tile_activations[s.queue.tiles[i]]++;
            s.active.store(active, std::memory_order_relaxed);
            tiles_active_ += active;
            published_.store(batch + 1, std::memory_order_release);
            if (active == 0) finish(batch);
        }
    }

    // A tile of the oldest published batch that has tiles left, once the same tile of the
    // batches before it is done. While it waits for that, the worker does front-end work.
    bool take_tile(WorkerState& worker) {
        size_t batch = 0;
        uint32_t index = 0;
        for (;;) {
            batch = back_end_batch_.load(std::memory_order_acquire);
            if (batch >= published_.load(std::memory_order_acquire)) return false;
            BatchSlot& s = slot(batch);
            uint64_t claim = s.claim.load(std::memory_order_acquire);
            index = uint32_t(claim);
            // Every tile claimed, or the batch done and its slot holding a later one: on to the
            // next batch.
            if (claim >> 32 != batch || index >= s.active.load(std::memory_order_relaxed)) {
                back_end_batch_.compare_exchange_strong(batch, batch + 1);
                continue;
            }
            if (s.claim.compare_exchange_weak(claim, claim + 1, std::memory_order_acq_rel)) break;
        }
        BatchSlot& s = slot(batch);
        const uint32_t tile = s.queue.tiles[index];
        const uint32_t ticket = s.ticket[index];
        std::atomic<uint32_t>& completed = context_.tile_completed[tile];
        for (unsigned idle = 0; completed.load(std::memory_order_acquire) != ticket;) {
            if (failed_.load(std::memory_order_relaxed)) return true;
            if (take_chunk(worker)) {
                idle = 0;
            } else {
                wait_a_little(idle++);
            }
        }
        draws_[batch_draw_[batch]].back_end(context_, tile, s, worker);
        completed.store(ticket + 1, std::memory_order_release);
        if (s.tiles_done.fetch_add(1, std::memory_order_acq_rel) + 1 ==
            s.active.load(std::memory_order_relaxed))
            finish(batch);
        return true;
    }

    // The batch's last tile is done (or it had none): its slot is emptied for batch + slots.
    void finish(size_t batch) {
        reset_slot(slot(batch), batch + slots_);
        finished_.fetch_add(1, std::memory_order_acq_rel);
    }

    PipelineContext& context_;
    std::span<const DrawWork> draws_;
    size_t batches_ = 0;
    std::vector<size_t> first_batch_;   // per draw
    std::vector<uint32_t> batch_draw_;  // per batch: its draw
    const size_t slots_;
    const int chunks_;
    std::atomic<size_t> next_chunk_{0};      // batch * chunks + chunk of the next chunk
    std::atomic<size_t> published_{0};       // batches whose tiles have their tickets
    std::atomic<size_t> back_end_batch_{0};  // the oldest batch that may have unclaimed tiles
    std::atomic<size_t> finished_{0};        // batches whose every tile is done
    std::atomic<bool> failed_{false};        // a worker threw: the others stop
    std::mutex publish_mutex_;
    uint64_t tiles_active_ = 0;  // under publish_mutex_
};

}  // namespace

uint64_t run_batches_overlapped(PipelineContext& context, std::span<const DrawWork> draws) {
    OverlappedBatches schedule(context, draws);
    context.pool.run_shared([&](int w) { schedule.run_worker(context.workers[size_t(w)]); });
    return schedule.tiles_active();
}

}  // namespace tessera::detail
