//! Duration hints: an imported graph's task times set as its operations' robot and human durations.

use flexteam_model::Task;

/// The task with operation k's `robot_duration_s` and `human_duration_s` both set to
/// `durations[k]`: a published task time does not say who does the task. `None` leaves an
/// operation without hints; durations beyond the operations are ignored.
pub fn with_durations(mut task: Task, durations: &[Option<f64>]) -> Task {
    for (op, d) in task.operations.iter_mut().zip(durations) {
        op.robot_duration_s = *d;
        op.human_duration_s = *d;
    }
    task
}
