//! The thread a call of the tools runs on, with the stack it asks for: kept by the calling
//! thread for its next calls, where a thread was started and ended for each. A worker serves
//! all its calls from one thread, and so keeps one helper for its life; a compiling thread of
//! a run keeps one for the run. A call asking for more stack than its thread's helper has gets
//! a new helper with that stack.

use std::cell::RefCell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::mpsc;

use crate::Unavailable;

type Job = Box<dyn FnOnce() + Send>;

/// A thread waiting for jobs, with `stack_bytes` of stack; it ends when its sender drops (its
/// calling thread ended, or took a bigger helper).
struct Helper {
    stack_bytes: usize,
    jobs: mpsc::Sender<Job>,
}

impl Helper {
    fn start(stack_bytes: usize) -> Result<Helper, Unavailable> {
        let (jobs, waiting) = mpsc::channel::<Job>();
        std::thread::Builder::new()
            .name("luz-khronos".into())
            .stack_size(stack_bytes)
            .spawn(move || {
                for job in waiting {
                    job();
                }
            })
            .map_err(|e| Unavailable(format!("cannot start a thread for the tool: {e}")))?;
        Ok(Helper { stack_bytes, jobs })
    }
}

thread_local! {
    static HELPER: RefCell<Option<Helper>> = const { RefCell::new(None) };
}

/// `run` on this thread's helper, one with at least `stack_bytes` of stack; a panic in it is
/// an [`Unavailable`], and the helper stays.
pub(crate) fn on_own_stack<T: Send + 'static>(
    stack_bytes: usize,
    run: impl FnOnce() -> Result<T, Unavailable> + Send + 'static,
) -> Result<Result<T, Unavailable>, Unavailable> {
    let (answer, answered) = mpsc::sync_channel(1);
    let job: Job = Box::new(move || {
        let _ = answer.send(catch_unwind(AssertUnwindSafe(run)));
    });
    HELPER.with(|cell| {
        let mut helper = cell.borrow_mut();
        if helper.as_ref().is_none_or(|h| h.stack_bytes < stack_bytes) {
            *helper = Some(Helper::start(stack_bytes)?);
        }
        let sent = helper.as_ref().map(|h| h.jobs.send(job));
        if !matches!(sent, Some(Ok(()))) {
            *helper = None;
            return Err(Unavailable("the tool's thread ended".into()));
        }
        Ok(())
    })?;
    match answered.recv() {
        Ok(Ok(result)) => Ok(result),
        Ok(Err(_)) => Err(Unavailable("the tool's thread panicked".into())),
        Err(_) => Err(Unavailable("the tool's thread ended".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thread_id() -> Result<String, Unavailable> {
        Ok(format!("{:?}", std::thread::current().id()))
    }

    #[test]
    fn a_thread_keeps_its_helper_until_a_call_needs_more_stack() {
        let first = on_own_stack(1 << 20, thread_id).unwrap().unwrap();
        let again = on_own_stack(1 << 20, thread_id).unwrap().unwrap();
        let smaller = on_own_stack(1 << 16, thread_id).unwrap().unwrap();
        assert_eq!(first, again);
        assert_eq!(first, smaller);
        let bigger = on_own_stack(4 << 20, thread_id).unwrap().unwrap();
        assert_ne!(first, bigger);
        let here = format!("{:?}", std::thread::current().id());
        assert_ne!(here, bigger);
    }

    #[test]
    fn a_panic_is_unavailable_and_the_helper_goes_on() {
        let panicked = on_own_stack(1 << 20, || -> Result<(), Unavailable> { panic!("boom") });
        assert_eq!(
            panicked,
            Err(Unavailable("the tool's thread panicked".into()))
        );
        assert_eq!(on_own_stack(1 << 20, || Ok(7)).unwrap(), Ok(7));
    }
}
