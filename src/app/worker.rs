//! Native only: the third executor of [`crate::machine`], worker threads
//! that step any [`Machine`], so that no frame of the window waits for a
//! solver run (the browser build, single-threaded, steps its machines
//! within a frame budget instead: [`crate::machine::run_within`]).
//!
//! [`Worker`]: the UI thread submits jobs under ids and says which ids it
//! still wants, in priority order; each thread takes the most wanted job
//! nobody is running, steps it for a slice of about [`SLICE`] (or until it
//! is no longer wanted, checked after every step: at most one solver run
//! is wasted on a job dropped), sends what it yields and its outcome back
//! over a channel, and puts it back if it is still wanted. The results of
//! a job are those of the same machine stepped on the UI thread: each job
//! is independent and deterministic. The app runs two: the curves' tracers
//! (`Worker<Tracer>`, one or two threads) and the operating point's slow
//! path (`Worker<Solve>`, one thread, the latest request only).

use crate::machine::{self, Machine, Step};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a thread steps one job before it looks for a more wanted one.
pub const SLICE: Duration = Duration::from_millis(5);

/// What a worker sends back about a job.
#[derive(Debug)]
pub enum Report<Y, O> {
    /// A value the job yielded along the way.
    Item(u64, Y),
    /// The job ended with this outcome.
    Done(u64, O),
}

/// The jobs waiting to run, and the ids wanted.
struct Queue<M> {
    waiting: Vec<(u64, M)>,
    /// Ids wanted now, most wanted first.
    wanted: Vec<u64>,
    shutdown: bool,
}

impl<M> Queue<M> {
    /// Take the most wanted waiting job.
    fn take(&mut self) -> Option<(u64, M)> {
        let rank = |id: u64| self.wanted.iter().position(|&w| w == id);
        let best = (0..self.waiting.len())
            .filter_map(|i| rank(self.waiting[i].0).map(|r| (r, i)))
            .min()?;
        Some(self.waiting.swap_remove(best.1))
    }

    fn still_wanted(&self, id: u64) -> bool {
        !self.shutdown && self.wanted.contains(&id)
    }
}

struct Shared<M> {
    queue: Mutex<Queue<M>>,
    wake: Condvar,
}

impl<M> Shared<M> {
    fn lock(&self) -> MutexGuard<'_, Queue<M>> {
        lock(&self.queue)
    }
}

/// Lock `m`, going on after a panic elsewhere: no thread here panics while
/// holding a lock with its data half-changed (steps run unlocked), so the
/// data is consistent.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The reports a worker of `M` sends.
pub type ReportOf<M> = Report<<M as Machine>::Item, <M as Machine>::Output>;

/// Threads stepping jobs of one kind of [`Machine`] by priority.
pub struct Worker<M: Machine> {
    shared: Arc<Shared<M>>,
    rx: Receiver<ReportOf<M>>,
    threads: Vec<JoinHandle<()>>,
}

impl<M> Worker<M>
where
    M: Machine + Send + 'static,
    M::Item: Send + 'static,
    M::Output: Send + 'static,
{
    /// Start `threads` threads (at least one).
    pub fn new(threads: usize) -> Worker<M> {
        let shared = Arc::new(Shared {
            queue: Mutex::new(Queue {
                waiting: vec![],
                wanted: vec![],
                shutdown: false,
            }),
            wake: Condvar::new(),
        });
        let (tx, rx) = channel();
        let threads = (0..threads.max(1))
            .map(|_| {
                let shared = Arc::clone(&shared);
                let tx = tx.clone();
                std::thread::spawn(move || work(&shared, &tx))
            })
            .collect();
        Worker {
            shared,
            rx,
            threads,
        }
    }

    /// Queue a job under `id` (it runs once `id` is wanted).
    pub fn submit(&self, id: u64, job: M) {
        self.shared.lock().waiting.push((id, job));
        self.shared.wake.notify_all();
    }

    /// The ids wanted now, most wanted first; waiting jobs of other ids
    /// are dropped, running ones after their current step.
    pub fn want(&self, ids: &[u64]) {
        let mut q = self.shared.lock();
        q.wanted = ids.to_vec();
        q.waiting.retain(|(id, _)| ids.contains(id));
        drop(q);
        self.shared.wake.notify_all();
    }

    /// Everything the threads sent since the last call.
    pub fn drain(&self) -> Vec<ReportOf<M>> {
        self.rx.try_iter().collect()
    }
}

impl<M: Machine> Drop for Worker<M> {
    fn drop(&mut self) {
        self.shared.lock().shutdown = true;
        self.shared.wake.notify_all();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// Wait for the most wanted job; `None` at shutdown.
fn next_job<M>(shared: &Shared<M>) -> Option<(u64, M)> {
    let mut q = shared.lock();
    loop {
        if q.shutdown {
            return None;
        }
        if let Some(job) = q.take() {
            return Some(job);
        }
        q = shared.wake.wait(q).unwrap_or_else(|e| e.into_inner());
    }
}

/// A thread's loop: take the most wanted job, step it for a slice while it
/// is wanted, put it back if it is still wanted and not done.
fn work<M: Machine>(shared: &Shared<M>, tx: &Sender<ReportOf<M>>) {
    while let Some((id, mut job)) = next_job(shared) {
        let start = Instant::now();
        let keep = loop {
            match machine::step(&mut job) {
                Step::Pending => {}
                Step::Yield(y) => {
                    if tx.send(Report::Item(id, y)).is_err() {
                        return;
                    }
                }
                Step::Done(o) => {
                    let _ = tx.send(Report::Done(id, o));
                    break false;
                }
            }
            if !shared.lock().still_wanted(id) {
                break false;
            }
            if start.elapsed() >= SLICE {
                break true;
            }
        };
        if keep {
            let mut q = shared.lock();
            if q.still_wanted(id) {
                q.waiting.push((id, job));
                drop(q);
                shared.wake.notify_one();
            }
        }
    }
}
