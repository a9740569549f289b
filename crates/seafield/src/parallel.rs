//! Two independent pieces of work on two threads, where a second thread can be had: the
//! checks and outlines of a chart's largest rings ([`crate::obstacle`], [`crate::geometry`]).

use std::sync::Mutex;

/// Runs `a` here and `b` on a second thread, and gives both results; one after the other
/// when there is a single core (or no threads at all) or a thread cannot be started. A
/// panic in `b` is passed on, as if `b` had run here.
pub(crate) fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA,
    B: FnOnce() -> RB + Send,
    RB: Send,
{
    if !std::thread::available_parallelism().is_ok_and(|n| n.get() > 1) {
        return (a(), b());
    }
    // `b` stays here until the thread takes it: a thread that cannot start leaves it to run
    // on this one.
    let waiting = Mutex::new(Some(b));
    std::thread::scope(|threads| {
        let spawned = std::thread::Builder::new().spawn_scoped(threads, || {
            let b = waiting.lock().ok().and_then(|mut w| w.take());
            b.map(|b| b())
        });
        let ra = a();
        let rb = match spawned {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|e| std::panic::resume_unwind(e)),
            Err(_) => None,
        };
        let rb = rb.unwrap_or_else(|| {
            let b = waiting
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .expect("the work not taken by a thread is still here");
            b()
        });
        (ra, rb)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_results_come_back_in_order() {
        let v: Vec<u64> = (0..1000).collect();
        let (a, b) = join(
            || v[..500].iter().sum::<u64>(),
            || v[500..].iter().sum::<u64>(),
        );
        assert_eq!((a, b), (124_750, 374_750));
    }

    #[test]
    fn a_panic_on_the_other_thread_is_passed_on() {
        let caught = std::panic::catch_unwind(|| join(|| 1, || -> u32 { panic!("b failed") }));
        assert!(caught.is_err());
    }
}
