// Bounding-sphere skips decided for a whole GPU warp at once (the interpreters of eval.h,
// eval_gradient.h and eval_segment.h).
//
// Why. A thread that skips a Bound's subtree jumps ahead in the program while its neighbours
// evaluate the subtree, and from then on the warp's threads stand at different instructions
// of the interpreter's loop: they do not reconverge before the loop ends, so the rest of the
// program runs once per group of threads instead of once per warp. So a warp skips a subtree
// only where all its threads may (a vote); where some may not, every thread evaluates it, and
// those that could have skipped replace its value, at its last instruction, by the value the
// skip pushes. The result is the same, bit for bit, as the thread's own skip (the CPU's
// batched interpreters do the same for their lanes, eval_batch.h and simd_eval.h, and the
// tests compare them with evaluate()). For a value or a gradient the replacement changes
// nothing where the bound holds (the subtree cannot lower the union there), but the segment
// evaluator's slope lines and the hierarchy's visit counts would show its absence. Threads
// that vote together may stand at different Bounds (different programs' ranges, the
// hierarchy's blocks): each skips only where its own test says so. On the CPU a thread is its
// own group: the vote is its own test, and nothing is deferred.
#pragma once

#include "marcher/hd.h"
#include "marcher/program.h"

namespace marcher {

// Whether every thread of the calling group wants the skip: the active threads of the warp on
// the GPU, the thread itself on the CPU.
struct WarpVote {
    MARCH_HD static bool all(bool skip) {
#ifdef __CUDA_ARCH__
        return __all_sync(__activemask(), skip);
#else
        return skip;
#endif
    }
};

// A group that never agrees: every skip is deferred. For the tests, which run the GPU's
// deferred path on the CPU and require evaluate()'s bits.
struct NeverAgree {
    MARCH_HD static bool all(bool) { return false; }
};

// The subtrees this thread evaluates though its own Bound let it skip, innermost last, by their
// last instruction. At most one per nesting level of Bounds, so kMaxStack bounds their number.
class DeferredSkips {
public:
    // At a Bound at index i whose own test is `skip`: true where the group skips (the caller
    // pushes the skip's value and jumps past the subtree); else the subtree is evaluated, this
    // thread's skip deferred to its end.
    template <class Vote>
    MARCH_HD bool group_skips(bool skip, const Instr& bound, int i) {
        if (Vote::all(skip)) return true;
        if (skip) last_[n_++] = i + bound.skip;
        return false;
    }
    // Whether a skip is pending: the values computed now are replaced at its end (a caller
    // counting work, as the hierarchy's visits, does not count them).
    MARCH_HD bool pending() const { return n_ > 0; }
    // After instruction i (or a jump to i): the top of the stack becomes `skipped` for every
    // deferred subtree that ends there.
    template <class Smp>
    MARCH_HD void settle(int i, Smp& top, const Smp& skipped) {
        for (; n_ > 0 && last_[n_ - 1] == i; --n_) top = skipped;
    }

private:
    int last_[kMaxStack];
    int n_ = 0;
};

} // namespace marcher
