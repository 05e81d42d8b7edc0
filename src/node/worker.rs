//! The worker thread (`qg-lc`): limit cycles by Newton shooting for each new parameter set and
//! a speed controller for each `cmd_vel`, off the loop (tens of ms each). The latest request
//! wins; a result is applied only if no newer request arrived meanwhile.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::thread::JoinHandle;
use std::time::Duration;

use ros2_client::ros2::LogLevel;

use super::control::{Control, Job};
use super::lock;
use super::log::{Logger, Rejections};
use crate::analysis::regulation::SpeedController;
use crate::analysis::spatial::{FRICTION_COEFFICIENT, HeadingController, LimitReason};
use crate::rt::{ResetPoint, Target};

/// Starts the worker; it stops within 100 ms of `stop` and hands its queue back.
pub(crate) fn spawn(
    jobs: mpsc::Receiver<Job>,
    control: Arc<Mutex<Control>>,
    rejections: Arc<Rejections>,
    log: Logger,
    stop: Arc<AtomicBool>,
) -> std::io::Result<JoinHandle<mpsc::Receiver<Job>>> {
    std::thread::Builder::new()
        .name("qg-lc".into())
        .spawn(move || {
            // Started by a thread of the DDS side, it may have inherited its real-time policy
            // (`dds_realtime_priority`): shooting for tens of ms must not hold a core at it.
            if let Err(e) = crate::rt::leave_realtime() {
                log.log(LogLevel::Warn, &format!("qg-lc: {e}"));
            }
            while !stop.load(Ordering::Relaxed) {
                let Ok(mut job) = jobs.recv_timeout(Duration::from_millis(100)) else {
                    continue;
                };
                while let Ok(newer) = jobs.try_recv() {
                    job = newer;
                }
                run_job(job, &control, &rejections, &log);
            }
            jobs
        })
}

/// One job: the gait, then its heading controller.
fn run_job(job: Job, control: &Mutex<Control>, rejections: &Rejections, log: &Logger) {
    let Some(speed) = run_gait_job(job, control, rejections, log) else {
        return;
    };
    if job.steer {
        heading_job(job, speed, control, rejections, log);
    }
}

/// The heading controller for the gait at `speed` (the steering map's tables: hundreds of
/// turning gaits, a fraction of a second), applied if no newer job came meanwhile.
fn heading_job(
    job: Job,
    speed: f64,
    control: &Mutex<Control>,
    rejections: &Rejections,
    log: &Logger,
) {
    match HeadingController::new(&job.params, speed, FRICTION_COEFFICIENT, 0.0, 0.0) {
        Ok(hc) => {
            let mut c = lock(control);
            if c.generation != job.generation {
                return;
            }
            let (followed, clipped) = c.set_heading_controller(hc);
            let asked = c.yaw_rate_request;
            drop(c);
            let why = match hc.limit().reason {
                LimitReason::FrictionCone => "the friction cone",
                LimitReason::Unstable => "the last stable steady turn",
                LimitReason::NoTurningGait => "the last steady turn",
            };
            log.log(
                LogLevel::Info,
                &format!(
                    "heading control at {speed:.3} m/s: up to {:.3} rad/s (steering offset ≤ {:.4} rad; the limit is {why}, friction cone μ_f = {FRICTION_COEFFICIENT})",
                    hc.max_yaw_rate(),
                    hc.limit().gait.steering,
                ),
            );
            if clipped {
                rejections.clip(
                    "cmd_vel",
                    &format!(
                        "angular.z = {asked} rad/s is beyond what the template can turn at {speed} m/s; following {followed:.4} rad/s"
                    ),
                );
            }
        }
        Err(e) => log.log(
            LogLevel::Warn,
            &format!(
                "no heading control at {speed} m/s ({e}); the template keeps its previous heading control"
            ),
        ),
    }
}

/// The gait of one job: computes without the lock, then applies the result if it is still
/// current. Returns the gait's speed if it was applied (the heading controller is built for it).
fn run_gait_job(
    job: Job,
    control: &Mutex<Control>,
    rejections: &Rejections,
    log: &Logger,
) -> Option<f64> {
    let current = |c: &Control| c.generation == job.generation;
    if let Some(v) = job.speed {
        match SpeedController::new(&job.params, v) {
            Ok(ctl) => {
                let mut c = lock(control);
                if current(&c) {
                    c.set_target(Target::regulated(ctl));
                    c.send_target();
                    c.resets.write(ResetPoint::of_controller(&ctl));
                    drop(c);
                    log.log(
                        LogLevel::Info,
                        &format!(
                            "speed regulation at {v} m/s: feed-forward δ = {:.5} m, d(ẋ*)/dδ = {:.3} m/s per m",
                            ctl.gait().params.amplitude,
                            ctl.gait().sensitivity[0]
                        ),
                    );
                    return Some(v);
                }
                return None;
            }
            Err(e) if job.from_cmd_vel => {
                rejections.reject(
                    "cmd_vel",
                    &format!("{e}; the gait keeps its current amplitude"),
                );
                let mut c = lock(control);
                if current(&c) {
                    // Back to what the loop runs.
                    c.speed_request = c.target.controller.map(|k| k.commanded());
                }
                return None;
            }
            Err(e) => {
                let mut c = lock(control);
                if !current(&c) {
                    return None;
                }
                c.speed_request = None;
                let fixed = Target::fixed(job.params, c.target.commanded_speed);
                c.set_target(fixed);
                c.send_target();
                drop(c);
                log.log(
                    LogLevel::Warn,
                    &format!(
                        "speed regulation at {v} m/s is not possible with the new parameters ({e}); running them at their amplitude, regulation off"
                    ),
                );
            }
        }
    }
    match ResetPoint::limit_cycle(job.params) {
        Ok(point) => {
            let mut c = lock(control);
            c.resets.write(point);
            if current(&c) && !c.regulating() {
                c.target.commanded_speed = point.speed;
                c.send_target();
            }
            current(&c).then_some(point.speed)
        }
        Err(e) => {
            log.log(
                LogLevel::Warn,
                &format!(
                    "no limit cycle for the new parameters ({e}); a fall would reset to the previous one"
                ),
            );
            None
        }
    }
}
