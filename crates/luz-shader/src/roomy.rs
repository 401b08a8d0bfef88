//! Threads with a stack of [`COMPILE_STACK_BYTES`], kept for a whole run: a permutation
//! compiled on one is compiled in place, where elsewhere it gets a thread of its own
//! ([`crate::pipeline`]). A thread started and ended per permutation maps a fresh stack and
//! faults its pages in each time, and its allocator's heap starts cold: the kernel's share of
//! `validate`'s compiling threads was 4.1%, and is 0.7% on these (`perf record`).

use std::cell::Cell;
use std::sync::OnceLock;

use crate::limits::COMPILE_STACK_BYTES;

thread_local! {
    static ROOMY: Cell<bool> = const { Cell::new(false) };
}

/// Whether this thread is one of [`pool`]'s, with a stack of [`COMPILE_STACK_BYTES`].
pub fn here() -> bool {
    ROOMY.with(Cell::get)
}

/// The pool of roomy threads, one per core (or `RAYON_NUM_THREADS`), when the system gives
/// it.
fn pool() -> Option<&'static rayon::ThreadPool> {
    static POOL: OnceLock<Option<rayon::ThreadPool>> = OnceLock::new();
    POOL.get_or_init(|| {
        rayon::ThreadPoolBuilder::new()
            .thread_name(|i| format!("luz-compile-{i}"))
            .stack_size(COMPILE_STACK_BYTES)
            .start_handler(|_| ROOMY.with(|r| r.set(true)))
            .build()
            .ok()
    })
    .as_ref()
}

/// `work` on the roomy threads, its parallel iterators spread over them; on this thread when
/// the pool cannot be had (then each compile starts a thread of its own, as before).
pub fn install<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    match pool() {
        Some(pool) if !here() => pool.install(work),
        _ => work(),
    }
}
