//! Strategy `memory`: the paper's coordination with a world model that remembers and forgets, view planning, verified dispatches, chain inference, failure handling and smarter selection (execution.md's six points).
//!
//! Every decision starts from the beliefs ([`crate::world_model`]) and ends in one command:
//!
//! 1. **Absorb.** New observations update the beliefs of every position an image showed
//!    (the robot asks perception for every task position in the field of view, not only
//!    the ones it needs). An operation whose postconditions are seen fulfilled, where that
//!    proves it done ([`crate::evidence`]), is completed, and so are all its ancestors:
//!    the precedence graph says they were done first. This is also how a chain a human
//!    ran behind the robot's back (bottle, then lid on it) is caught up: the lid on top
//!    proves both.
//! 2. **Classify** the frontier (I1, then I2) from fresh beliefs: *active* (preconditions
//!    believed fulfilled), *blocked* (one believed false: in progress by someone else, so
//!    in I2, and its places count as human activity), or *unknown* (something to look at).
//!    An operation blocked for a while also has its descendants' postconditions looked at.
//! 3. **Act.** The best active operation ([`Memory::score`]: believed ready, on the critical
//!    path, far from where humans were last seen working, of a kind the humans leave to the
//!    robot, the model's capability weight, the paper's branch bias, no extra image
//!    needed) is dispatched if verified ([`Memory::verified`]), else the images verifying
//!    it are taken. An operation not yet known ready competes too, at a small discount
//!    ([`Weights::unknown`]): when it would be the best, its images come first, so the
//!    critical path is not left to whatever the robot happened to know ready. Without an
//!    active one, the planner ([`crate::views`]) covers what is
//!    unknown or due for another look with few images; with nothing due, the robot keeps
//!    watching what others are doing ([`MemoryConfig::idle_look_after_s`]), and waits only
//!    when there is nothing to watch.
//!
//! **Safety.** The conditions at the position the operation starts at (the grasp, or the
//! stamp) must be seen fulfilled in an image at most [`MemoryConfig::verify_max_age_s`]
//! old, 0 by default: the dispatch is issued at the instant of that image, and since a
//! human's reach shows as a hand there and a grasp removes the object, nobody can have
//! started the operation unseen. By default ([`MemoryConfig::verify_all_in_sweep`]) every
//! other precondition must be seen in the run of images taken for this dispatch, after
//! the operation was chosen, the grasp image last. When the operation a run was taken for
//! is lost mid-run (a person took its object), the run goes on for the next choice: its
//! images are as recent for that one, and they show its places too when one image can
//! (`Memory::fallback`). Without it, the other preconditions
//! may come from older images taken after the predecessors were known done: the model
//! says only this operation touches those positions then, but a world that has drifted
//! from the model (two same-type objects swapped unseen) breaks that, and the safety
//! property test found invalid dispatches that way, so it is not the default.
//!
//! **Failures.** A failed dispatch forgets what was believed at the operation's places,
//! so S and R are looked at again before any retry; after
//! [`MemoryConfig::max_failures`] failures on one operation it is reported
//! ([`Note::GaveUp`]) and left to the humans in I2.

use crate::EngineError;
use crate::plan::{Plan, Point, RobotSpec};
use crate::port::{Command, Feedback, How, Note, Observation, Outcome, SensorOp};
use crate::progress::Progress;
use crate::strategy::{Coordinator, Strategy};
use crate::views::{self, Fov};
use crate::world_model::{AgeingPolicy, Source, Tri, WorldModel};
use flexteam_model::Condition;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::sync::Arc;

#[cfg(test)]
mod tests;

/// The knobs of `memory`; the defaults are the product's.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryConfig {
    pub ageing: AgeingPolicy,
    /// The usable part of one camera image.
    pub fov: Fov,
    /// The oldest the image showing the grasp position may be at the dispatch, seconds.
    /// 0: the dispatch is issued at the instant of that image.
    pub verify_max_age_s: f64,
    /// Every precondition (not only the grasp position's) must be seen in the images
    /// taken back to back right before the dispatch.
    pub verify_all_in_sweep: bool,
    /// Believe what the model says the robot cannot see yet: the initial state (seen at
    /// time 0, ageing like any other belief), so that the first dispatch needs only its
    /// grasp image, and what lies under an object the robot itself took away. The cell is
    /// set up and run as the model says: the paper's assumption too. The grasp position is
    /// still always verified by an image.
    pub trust_model: bool,
    /// Failed dispatches of one operation before it is left to the humans.
    pub max_failures: u32,
    /// How long an operation given up stays left to the humans before the robot tries it
    /// again (when it is still to be done), seconds.
    pub retry_given_up_after_s: f64,
    /// How long an operation must look stuck (preconditions and postconditions false)
    /// before its descendants' postconditions are looked for, seconds: about a person's
    /// pick, so that a chain carried on by hand is followed while it happens (3 s left the
    /// stamping example's last unload unseen for 3 s after it was done).
    pub probe_after_s: f64,
    /// How often such a descendant's postcondition is looked at again, seconds: longer,
    /// because operations can take much longer than a pick (the Scholl graphs' do).
    pub probe_every_s: f64,
    /// How many levels of descendants are looked for: a human can carry one object through
    /// a long chain while the robot only ever sees hands, and the chain's end is where the
    /// object finally rests in view.
    pub probe_depth: usize,
    /// At most this many descendants per stuck operation, nearest levels first.
    pub max_probes: usize,
    /// An operation seen begun by someone else counts as done this long after it was seen
    /// begun, or after an image last showed its end not reached (see `Memory::overdue`):
    /// partners finish what they began (a human leaving finishes the operation in hand
    /// first), and its end may be out of the camera's sight for good, or undone by the
    /// next operation into a state that looks like the one before.
    pub begun_done_after_s: f64,
    /// An operation seen begun by someone else is most likely done this long after, and a
    /// verification image shows where it ends when it can (see `Memory::likely_done`),
    /// seconds: in the simulated cell a person's pick and place take 2.8 s, 3.4 s at one
    /// spread's length. Sooner, the image showed the place while the hand was still on
    /// its way there (1,000 seeds, assembly with 1 human: near people 0.81 -> 0.87 x
    /// `paper` at 3 s); 5 s: makespan x oracle 1.169 -> 1.164 there, palletizing with 1
    /// human 1.162 -> 1.158, with 2 humans 1.184 -> 1.182, near people unchanged.
    pub begun_shown_after_s: f64,
    /// Near a run's end, when at most this many operations are left that nobody else has
    /// begun, a verification image also shows where every operation someone else began
    /// ends, however recently it was begun, when it can after what it must show and the
    /// places [`MemoryConfig::begun_shown_after_s`] puts in it (see `Memory::view`). The
    /// run ends when the robot has seen the others' last operations done, and an image
    /// that shows them with no image more ends it sooner: palletizing with 2 humans, a
    /// person's lid went on 0.1 s before the robot's own, and the image after it showed
    /// two pallet places of four when 7 cm further it showed all four, which took another
    /// image 0.64 s later. Throughout the run, the images off their centre made assembly
    /// with 1 human slower (3,000 seeds: makespan x oracle 1.150 -> 1.165, median); at
    /// 2, only the ends of runs change (palletizing with 1 human 1.139 -> 1.135, with 2
    /// 1.186 -> 1.183, the others unchanged; at 4, assembly's 1.165 again).
    pub endgame_ops: usize,
    /// A verification image also shows, last, where the robot's other candidates start
    /// and where every operation someone else began ends, as many as one image can after
    /// what [`MemoryConfig::begun_shown_after_s`] and [`MemoryConfig::endgame_ops`] put in
    /// it, when that makes the camera's way to the image and on from it at most this much
    /// longer than for the image of its targets alone, metres. Free of that bound, the
    /// images off their centre made assembly with 1 human slower (3,000 seeds: makespan x
    /// oracle 1.150 -> 1.165, median); within 0.08 m (10,000 seeds): assembly with 1
    /// human 1.150 -> 1.144, palletizing with 1 human 1.136 -> 1.128, with 2 humans
    /// 1.181 -> 1.175, the three other cells with people unchanged. Over 1,000 seeds,
    /// 0.06 m to 0.12 m measured the same; within 0.03 m palletizing gained less (1.138
    /// and 1.179 instead of 1.133 and 1.173, with 1 and 2 humans); within 0.2 m
    /// assembly's 1.165 came back.
    pub glance_detour_m: f64,
    /// After a hand was seen at a position, do not look there again for this long (it
    /// would show the hand again), seconds.
    pub hand_backoff_s: f64,
    /// How long a hand seen at a place counts as a sign that people work there, for the
    /// camera to keep clear of it, seconds.
    pub hand_recent_s: f64,
    /// A hand seen at a position with no other position this close works there, metres
    /// (0: a hand proves nothing): once an image shows the place clear again, the
    /// position has gone at least one state further than it was known to be (see
    /// `Memory::track`). Closer to another position, the hand may be working there
    /// instead: the simulated hand hides what lies within 0.08 m of it. It takes people to
    /// put a hand over a place only to work there, as the simulated ones do; where they
    /// reach across other places, set 0 (or have perception report no hands: a cell
    /// file's `[perception] hands_at_work = false`).
    pub hand_works_within_m: f64,
    /// How far images keep from where people are likely to put a hand next, when the
    /// positions they must show allow it, metres (0: they do not): the 0.15 m of
    /// `near_human_s` and a margin. Camera time near people fell by a quarter with it
    /// (palletizing with 1 human: 1.08 -> 0.92 x `paper`).
    pub clear_of_people_m: f64,
    /// The farthest an image is slid to keep clear of people, metres: farther, the travel
    /// and the positions the image no longer shows cost more than the time near people
    /// saved (1,000 seeds, palletizing with 1 human: 1.191 -> 1.162 x oracle, near people
    /// 0.82 -> 0.90 x `paper`; with 2 humans 1.197 -> 1.184, 0.86 -> 0.87; 0.085 m did
    /// about as well, 1.158 and 0.89 with 1 human but 0.89 near people with 2; 0.07 m
    /// brought near people to 0.97 with 1 human, 0.12 m the makespan to 1.170).
    pub clear_of_people_max_slide_m: f64,
    /// Each metre of the camera's way to a verification image and on that passes within
    /// the ageing's `near_m` of where people work counts this many metres more (see
    /// [`views::clear_way`]; 0: the way is not looked at). Against 0, with the final-wait
    /// looks (`only_others_left`), 10,000 seeds: stamping with 2 humans, near
    /// people 1.009 -> 0.982 x `paper`, makespan 1.057 -> 1.052 x oracle; palletizing
    /// with 1 human 1.149 -> 1.143 x oracle (near people 0.90 -> 0.92). 0.5 and 2 did
    /// about as well, 4 made assembly with 1 human slower (1,000 seeds: 1.166, not 1.154).
    pub near_way_weight: f64,
    /// With nothing to do, a position watched for others' progress is looked at again
    /// this long after its last image (one that showed a hand there too), whatever its
    /// freshness, seconds; 0: the camera keeps watching, one image after the other.
    /// Waiting for the belief to go stale instead (2 s near people, and 1 s after a hand)
    /// left the robot idle while the last operation, done under its eyes, waited to be
    /// noticed: assembly with 2 humans, 1,000 seeds, 1.11 -> 1.08 x oracle (0.5 s here
    /// gave 1.10).
    pub idle_look_after_s: f64,
    /// Bounds of a wait when nothing is due, seconds.
    pub min_wait_s: f64,
    pub max_wait_s: f64,
    /// Arm speed assumed for travel costs in selection, m/s.
    pub speed_hint: f64,
    /// Time one image is assumed to take (capture and classification), seconds.
    pub capture_hint_s: f64,
    /// The longest a tour of images looking around may be planned to take, seconds; well
    /// below the lifetime of a belief away from humans.
    pub look_budget_s: f64,
    /// Frontier operations considered per decision (from I1, then from I2).
    pub max_candidates: usize,
    /// Selection weights (see [`Memory::score`]), in seconds of robot time.
    pub weights: Weights,
}

/// What each preference is worth in [`Memory::score`], seconds of travel.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    /// Per operation on the longest path from this one to the goal.
    pub critical: f64,
    /// At a position a human works at (falling to 0 at twice the "near" distance).
    pub near_human: f64,
    /// Times the share of operations of this kind the humans were seen doing.
    pub human_kind: f64,
    /// A successor of the operation completed last (the paper's branch bias).
    pub branch: f64,
    /// Verified already: no image needed before the dispatch.
    pub verified: f64,
    /// Not yet believed ready (its images may show it is not): subtracted.
    pub unknown: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Weights {
            critical: 0.5,
            near_human: 3.0,
            human_kind: 2.0,
            branch: 0.5,
            verified: 2.0,
            unknown: 1.0,
        }
    }
}

impl Default for MemoryConfig {
    fn default() -> Self {
        MemoryConfig {
            ageing: AgeingPolicy::default(),
            fov: Fov::default(),
            verify_max_age_s: 0.0,
            verify_all_in_sweep: true,
            trust_model: true,
            max_failures: 3,
            retry_given_up_after_s: 30.0,
            probe_after_s: 1.0,
            probe_every_s: 3.0,
            probe_depth: 8,
            max_probes: 24,
            begun_done_after_s: 20.0,
            begun_shown_after_s: 5.0,
            endgame_ops: 2,
            glance_detour_m: 0.08,
            hand_backoff_s: 1.0,
            hand_recent_s: 3.0,
            hand_works_within_m: 0.08,
            clear_of_people_m: 0.17,
            clear_of_people_max_slide_m: 0.1,
            near_way_weight: 1.0,
            idle_look_after_s: 0.0,
            min_wait_s: 0.25,
            max_wait_s: 5.0,
            speed_hint: 0.5,
            capture_hint_s: 0.5,
            look_budget_s: 15.0,
            max_candidates: 32,
            weights: Weights::default(),
        }
    }
}

#[derive(Debug)]
enum State {
    Ready,
    /// An image is being taken at this pose.
    Sensing {
        pose: Point,
    },
    Executing {
        op: usize,
    },
    Waiting,
    Finished,
}

/// What a decision found about one frontier operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    Active,
    Blocked,
    Unknown,
}

/// The `memory` coordination agent for one robot.
#[derive(Debug)]
pub struct Memory {
    plan: Arc<Plan>,
    robot: RobotSpec,
    cfg: MemoryConfig,
    progress: Progress,
    world: WorldModel,
    /// Per position: the operations whose conditions or places mention it.
    ops_at: Vec<Vec<usize>>,
    /// Per operation: the position its first effect works at (grasp or stamp).
    grasp: Vec<Option<usize>>,
    /// Per operation: the positions of its places, and whether the robot reaches them all.
    places: Vec<Vec<usize>>,
    /// Per operation: the position of each precondition and of each postcondition, in
    /// order (looked up once: a decision evaluates hundreds of conditions).
    pre_at: Vec<Vec<Option<usize>>>,
    post_at: Vec<Vec<Option<usize>>>,
    /// Per operation: whether this robot may execute it: every place in its reach, and a
    /// capability weight above 0 (0 leaves it to the people: the robot only watches it).
    mine: Vec<bool>,
    /// Per operation: the longest path from it to the goal, itself included, in typical
    /// operations (see [`order_and_critical`]).
    critical: Vec<f64>,
    /// Per operation: its index in a topological order.
    rank: Vec<usize>,
    /// Per operation: when all its predecessors were known completed.
    ready_at: Vec<f64>,
    /// Per operation: when it was known completed (infinity: not yet).
    completed_at: Vec<f64>,
    /// Per operation and position it has a condition at: the operation that last touches
    /// the position before it (the model orders all operations at one position), if any.
    writer_before: Vec<Vec<(usize, Option<usize>)>>,
    /// Per operation: what its places show right after it, as the model expects (from its
    /// postconditions, else the preconditions of the next operation there).
    after: Vec<Vec<(usize, Observation)>>,
    /// Per operation: since when it looks in progress by someone else.
    blocked_since: Vec<Option<f64>>,
    failures: Vec<u32>,
    given_up: Vec<bool>,
    /// Claimed by another robot of the team right now: its operation, not ours.
    foreign: Vec<bool>,
    /// When each operation was last given up (see `MemoryConfig::retry_given_up_after_s`).
    given_up_at: Vec<f64>,
    /// Per position: the states it goes through in a correct execution, and how far along
    /// them it is known to be (see [`Memory::track`]).
    chain: Vec<Vec<crate::evidence::Step>>,
    /// Someone else works in the cell: a hand was seen, or an operation was found done or
    /// begun that this robot did not do. Until then a look-alike state cannot have been
    /// brought by anyone but this robot, which knows what it did ([`Memory::unresolved`]).
    others_seen: bool,
    anchor: Vec<usize>,
    /// Per position: a hand was seen working there (see
    /// [`MemoryConfig::hand_works_within_m`]) since its `anchor` was last set, so its next
    /// clear sighting is at least one state further on.
    worked: Vec<bool>,
    /// Per position: no other position within [`MemoryConfig::hand_works_within_m`].
    alone: Vec<bool>,
    /// Per position: the operation taken for begun because a hand was seen where it takes
    /// its object, until an image shows the place clear: if the object is still there,
    /// the hand took nothing, and the operation is free again.
    taking: Vec<Option<usize>>,
    /// Per operation: its last state at each of its places.
    last_step: Vec<Vec<(usize, usize)>>,
    /// Per operation: someone else has begun it (its object left its place): never
    /// dispatch it, wait for it to be seen done.
    started: Vec<bool>,
    /// When each started operation was first seen begun.
    started_at: Vec<Option<f64>>,
    /// Per started operation: the last clear image that showed one of its postconditions
    /// false in a state that cannot come after its end (see [`Memory::under_way`]):
    /// whoever began it still held its object then, however long they take, so
    /// [`MemoryConfig::begun_done_after_s`] counts from there.
    unfinished_at: Vec<Option<f64>>,
    /// The operations seen begun, in that order.
    begun: Vec<usize>,
    /// Per position: the last time a hand (`unknown`) was seen there.
    hand_at: Vec<Option<f64>>,
    /// Start of the current run of back-to-back images (reset by any other command, and
    /// when the robot starts verifying another operation: see `verifying`).
    sweep_start: Option<f64>,
    /// The operation whose preconditions the current sweep verifies. Images from before
    /// it was chosen never count for it, unless they were taken to verify one that was
    /// then lost: a sweep that began while the robot was only looking around can be
    /// seconds old, and a person may have acted meanwhile.
    verifying: Option<usize>,
    /// The rest of the current monitoring tour (camera poses), dropped when the robot acts.
    tour: Vec<Point>,
    arm: Point,
    last_completed: Option<usize>,
    /// Per kind of operation (template and object type): (done by others, by this robot).
    kinds: Vec<(u32, u32)>,
    /// Per operation: its kind, an index into `kinds`.
    kind_of: Vec<usize>,
    state: State,
    t: f64,
    notes: Vec<Note>,
    scratch: Scratch,
}

impl Memory {
    pub fn new(plan: Arc<Plan>, robot: RobotSpec) -> Memory {
        Memory::with_config(plan, robot, MemoryConfig::default())
    }

    pub fn with_config(plan: Arc<Plan>, robot: RobotSpec, cfg: MemoryConfig) -> Memory {
        let n = plan.len();
        // The positions the task mentions, in first-mention order (deterministic).
        let mut ids: Vec<String> = Vec::new();
        let mut seen: HashMap<String, usize> = HashMap::new();
        let mut mention = |id: &str, ids: &mut Vec<String>| -> Option<usize> {
            if let Some(&i) = seen.get(id) {
                return Some(i);
            }
            plan.position(id)?;
            seen.insert(id.to_string(), ids.len());
            ids.push(id.to_string());
            Some(ids.len() - 1)
        };
        let mut places = Vec::with_capacity(n);
        let mut per_op: Vec<Vec<usize>> = Vec::with_capacity(n);
        for op in &plan.ops {
            let own: Vec<usize> = op
                .places
                .iter()
                .filter_map(|p| mention(p, &mut ids))
                .collect();
            let mut all = own.clone();
            for c in op.pre.iter().chain(&op.post) {
                if let Some(p) = mention(c.position(), &mut ids)
                    && !all.contains(&p)
                {
                    all.push(p);
                }
            }
            places.push(own);
            per_op.push(all);
        }
        let positions: Vec<(String, Point)> = ids
            .into_iter()
            .map(|id| {
                let at = plan.position(&id).unwrap_or_default();
                (id, at)
            })
            .collect();
        let world = WorldModel::new(positions, cfg.ageing.clone());
        let r = cfg.hand_works_within_m;
        let square = Fov {
            half_x: r,
            half_y: r,
        };
        let alone: Vec<bool> = (0..world.len())
            .map(|p| {
                let at = world.point(p);
                r > 0.0
                    && world
                        .within(at, &square)
                        .iter()
                        .all(|&q| q == p || world.point(q).distance(at) > r)
            })
            .collect();
        let mut ops_at = vec![Vec::new(); world.len()];
        for (o, ps) in per_op.iter().enumerate() {
            for &p in ps {
                ops_at[p].push(o);
            }
        }
        let grasp = places.iter().map(|ps| ps.first().copied()).collect();
        let mut kind_ids: HashMap<(&str, Option<&str>), usize> = HashMap::new();
        let kind_of: Vec<usize> = plan
            .ops
            .iter()
            .map(|o| {
                let next = kind_ids.len();
                *kind_ids
                    .entry((o.template.as_str(), o.object_type.as_deref()))
                    .or_insert(next)
            })
            .collect();
        let n_kinds = kind_ids.len();
        let at = |cs: &[Condition]| cs.iter().map(|c| world.index(c.position())).collect();
        let pre_at = plan.ops.iter().map(|o| at(&o.pre)).collect();
        let post_at = plan.ops.iter().map(|o| at(&o.post)).collect();
        let mine = (0..plan.len())
            .map(|o| plan.robot_may_do(&robot, o))
            .collect();
        let (order, rank, critical) = order_and_critical(&plan);
        let (writer_before, after) = chains(&plan, &world, &order, &places);
        let mut chain: Vec<Vec<crate::evidence::Step>> = vec![Vec::new(); world.len()];
        for (id, steps) in &plan.expected.chains {
            if let Some(p) = world.index(id) {
                chain[p] = steps.clone();
            }
        }
        let mut last_step: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
        for (p, steps) in chain.iter().enumerate() {
            for (j, step) in steps.iter().enumerate() {
                if let Some(o) = step.op {
                    match last_step[o].iter_mut().find(|(q, _)| *q == p) {
                        Some(e) => e.1 = j,
                        None => last_step[o].push((p, j)),
                    }
                }
            }
        }
        let mut world = world;
        if cfg.trust_model {
            // Before anything ran, an operation without predecessors finds its positions
            // in the initial state, which its preconditions describe (nothing is stamped).
            for op in plan.ops.iter().filter(|o| o.pred.is_empty()) {
                for c in &op.pre {
                    let seen = match c {
                        Condition::ObjectAt { object_type, .. } => Observation::Object {
                            object_type: object_type.clone(),
                            stamped: false,
                        },
                        Condition::Empty { .. } => Observation::Empty,
                        _ => continue,
                    };
                    if let Some(p) = world.index(c.position()) {
                        world.assume(p, seen, 0.0);
                    }
                }
            }
        }
        Memory {
            progress: Progress::new(&plan),
            ops_at,
            grasp,
            places,
            pre_at,
            post_at,
            mine,
            critical,
            rank,
            ready_at: vec![0.0; n],
            completed_at: vec![f64::INFINITY; n],
            writer_before,
            after,
            blocked_since: vec![None; n],
            failures: vec![0; n],
            given_up: vec![false; n],
            foreign: vec![false; n],
            given_up_at: vec![0.0; n],
            anchor: vec![0; chain.len()],
            worked: vec![false; chain.len()],
            taking: vec![None; chain.len()],
            alone,
            others_seen: false,
            chain,
            last_step,
            started: vec![false; n],
            started_at: vec![None; n],
            unfinished_at: vec![None; n],
            begun: Vec::new(),
            hand_at: vec![None; world.len()],
            sweep_start: None,
            verifying: None,
            tour: Vec::new(),
            arm: robot.base,
            last_completed: None,
            kinds: vec![(0, 0); n_kinds],
            kind_of,
            state: State::Ready,
            t: 0.0,
            notes: Vec::new(),
            scratch: Scratch::default(),
            world,
            plan,
            robot,
            cfg,
        }
    }

    pub fn progress(&self) -> &Progress {
        &self.progress
    }

    pub fn world(&self) -> &WorldModel {
        &self.world
    }

    pub fn config(&self) -> &MemoryConfig {
        &self.cfg
    }

    /// Completes `op` and, first, every ancestor not completed yet (in topological order).
    fn complete_with_ancestors(&mut self, op: usize, how: How, t: f64, work: &mut Vec<usize>) {
        let mut todo = vec![op];
        let mut found: Vec<usize> = Vec::new();
        while let Some(o) = todo.pop() {
            if self.progress.is_completed(o) || found.contains(&o) {
                continue;
            }
            found.push(o);
            todo.extend(self.plan.ops[o].pred.iter().copied());
        }
        found.sort_by_key(|&o| self.rank[o]);
        for o in found {
            let how = if o == op { how } else { How::Observed };
            self.complete(o, how, t, work);
        }
    }

    fn complete(&mut self, op: usize, how: How, t: f64, work: &mut Vec<usize>) {
        if self.progress.is_completed(op) {
            return;
        }
        if how == How::Observed {
            self.others_seen = true;
        }
        let added = self.progress.complete(&self.plan, op, how, t);
        self.completed_at[op] = t;
        for &(p, j) in &self.last_step[op] {
            if j > self.anchor[p] {
                // The hand may have been this very step.
                self.anchor[p] = j;
                self.worked[p] = false;
            }
        }
        self.blocked_since[op] = None;
        self.last_completed = Some(op);
        let entry = &mut self.kinds[self.kind_of[op]];
        match how {
            How::Observed => entry.0 += 1,
            How::Executed => entry.1 += 1,
        }
        for s in added {
            self.ready_at[s] = t;
            work.push(s);
        }
    }

    /// Whether the beliefs prove `op` done (see [`crate::evidence`]).
    fn seen_done(&self, op: usize) -> bool {
        let info = &self.plan.ops[op];
        if info.post.is_empty() {
            return false;
        }
        let mut oldest = f64::INFINITY;
        for c in &info.post {
            match self.world.last_seen(c) {
                Some((true, b)) => oldest = oldest.min(b.t),
                _ => return false,
            }
        }
        let ready = self.progress.in_i1(op) || self.progress.in_i2(op);
        info.evidence.always || (info.evidence.when_ready && ready && oldest >= self.ready_at[op])
    }

    /// Completes whatever the beliefs at `changed` positions prove done, and catches up
    /// on the successors this makes ready.
    fn absorb(&mut self, changed: &[usize], t: f64) {
        let mut work: Vec<usize> = Vec::new();
        for &p in changed {
            work.extend(self.ops_at[p].iter().copied());
        }
        // Every op enters `work` a bounded number of times (once per change at one of its
        // positions, once when it becomes ready), so this ends.
        while let Some(o) = work.pop() {
            if self.progress.is_completed(o) || !self.seen_done(o) {
                continue;
            }
            self.complete_with_ancestors(o, How::Observed, t, &mut work);
        }
    }

    /// Matches a sighting of position `p` against the states the position goes through in
    /// a correct execution, from the one it is known to have reached on (or the one after,
    /// when a hand worked there since: its effect is done once the place shows clear
    /// again): the first match is the least progress the sighting proves. If that state
    /// was brought by an effect of operation X, X has begun (so its ancestors, among them
    /// every earlier operation at `p`, are done), and if it was X's last effect, X is done.
    /// Returns X and whether it is done.
    fn track(&mut self, p: usize, seen: &Observation) -> Option<(usize, bool)> {
        if seen.is_unknown() {
            return None;
        }
        let top = Self::top_of(seen);
        let steps = &self.chain[p];
        let from = self.anchor[p];
        // A hand worked here since: its effect is done now that the place shows clear.
        let start = from + usize::from(std::mem::take(&mut self.worked[p]));
        let j = (start..steps.len()).find(|&j| steps[j].top == top)?;
        if j == from {
            return None;
        }
        self.anchor[p] = j;
        steps[j].op.map(|x| (x, steps[j].finishes))
    }

    /// Someone else has begun `x`: never dispatch it, wait for it to be seen done (or for
    /// [`MemoryConfig::begun_done_after_s`] with no image showing it unfinished).
    fn begin(&mut self, x: usize, t: f64) {
        self.started[x] = true;
        self.others_seen = true;
        if self.started_at[x].is_none() {
            self.started_at[x] = Some(t);
            self.begun.push(x);
        }
    }

    /// What a clear sighting shows on top, as the position's states say it.
    fn top_of(seen: &Observation) -> crate::evidence::Top {
        match seen {
            Observation::Object {
                object_type,
                stamped,
            } => Some((object_type.clone(), *stamped)),
            _ => None,
        }
    }

    fn observe(&mut self, seen: Vec<(String, Observation)>, t: f64) {
        let mut changed = Vec::with_capacity(seen.len());
        let mut implied = Vec::new();
        for (id, obs) in seen {
            let Some(p) = self.world.index(&id) else {
                continue;
            };
            if obs.is_unknown() {
                self.hand_at[p] = Some(t);
                self.others_seen = true;
            }
            // A hand, not an unclear image: that one shows nobody at work.
            if obs == Observation::Hand && self.alone[p] && self.anchor[p] + 1 < self.chain[p].len()
            {
                self.worked[p] = true;
                // Where the next state comes from taking the object away, the hand is
                // taking it: that operation is under way (see the test
                // `a_hand_where_an_object_is_taken_next_shows_its_operation_begun` for
                // why only a taking). Only one ready to be done: a hand proves less than
                // the object gone, and must not complete what comes before.
                let next = &self.chain[p][self.anchor[p] + 1];
                if let (Some(x), false) = (next.op, next.finishes) {
                    let ready = self.plan.ops[x]
                        .pred
                        .iter()
                        .all(|&q| self.progress.is_completed(q));
                    if ready && !self.started[x] && !self.progress.is_completed(x) {
                        self.begin(x, t);
                        self.taking[p] = Some(x);
                    }
                }
            }
            let anchor = self.anchor[p];
            implied.extend(self.track(p, &obs));
            if let Some(x) = self.taking[p].take_if(|_| !obs.is_unknown()) {
                let unchanged =
                    self.anchor[p] == anchor && self.chain[p][anchor].top == Self::top_of(&obs);
                if unchanged && !self.progress.is_completed(x) {
                    self.started[x] = false;
                    self.started_at[x] = None;
                    self.unfinished_at[x] = None;
                    self.begun.retain(|&o| o != x);
                }
            }
            self.world.observe(p, obs, t);
            changed.push(p);
        }
        let mut work = Vec::new();
        for (x, done) in implied {
            if done {
                self.complete_with_ancestors(x, How::Observed, t, &mut work);
            } else {
                self.begin(x, t);
                for q in self.plan.ops[x].pred.clone() {
                    self.complete_with_ancestors(q, How::Observed, t, &mut work);
                }
            }
        }
        changed.extend(work.iter().flat_map(|&o| self.places[o].clone()));
        self.absorb(&changed, t);
        self.under_way();
    }

    /// Notes, for every operation someone else began, the latest clear image that shows
    /// its end not reached: a postcondition false, in a state that cannot come after its
    /// end (see [`Memory::maybe_later`]). After the beliefs took the images in, so that one
    /// they completed is left alone.
    fn under_way(&mut self) {
        let mut found = Vec::new();
        for &o in &self.begun {
            if self.progress.is_completed(o) {
                continue;
            }
            let since = self.started_at[o].unwrap_or(f64::INFINITY);
            let post = self.plan.ops[o].post.iter().zip(&self.post_at[o]);
            let latest = post
                .filter_map(|(c, p)| p.map(|p| (c, p)))
                .filter_map(|(c, p)| {
                    let b = self.world.belief(p)?;
                    let unfinished = b.source == Source::Image
                        && b.t >= since
                        && !b.seen.is_unknown()
                        && !b.seen.fulfils(c)
                        && !self.maybe_later(o, p, &b.seen, b.t);
                    unfinished.then_some(b.t)
                })
                .reduce(f64::max);
            if let Some(t) = latest {
                found.push((o, t));
            }
        }
        for (o, t) in found {
            let at = self.unfinished_at[o].get_or_insert(t);
            *at = at.max(t);
        }
    }

    /// Whether `seen` at `p` at time `t` may be a state after `o`'s end there rather than
    /// one before it (an empty station before the part comes, or after the next operation
    /// took it away): unless the first operation to bring such a later state was seen not
    /// done at another of its places, in an image no older than `t`. In a random model a
    /// place went back to what it showed before `o` and the operation that took it back
    /// had no other place to tell it done by: every image of the place renewed the wait,
    /// and the run stalled (the safety property test).
    fn maybe_later(&self, o: usize, p: usize, seen: &Observation, t: f64) -> bool {
        let steps = &self.chain[p];
        let Some(end) = steps.iter().rposition(|s| s.op == Some(o)) else {
            return true;
        };
        let top = Self::top_of(seen);
        // The model orders every operation at `p`: the first that brings the look-alike
        // back not done, none after it is either.
        let Some(next) = steps[end + 1..].iter().find(|s| s.top == top) else {
            return false;
        };
        let Some(w) = next.op else {
            return true;
        };
        let post = self.plan.ops[w].post.iter().zip(&self.post_at[w]);
        let mut others = post.filter_map(|(c, q)| q.filter(|&q| q != p).map(|q| (c, q)));
        !others.any(|(c, q)| {
            self.world.belief(q).is_some_and(|b| {
                b.source == Source::Image && b.t >= t && !b.seen.is_unknown() && !b.seen.fulfils(c)
            })
        })
    }

    /// What the robot knows after executing `op` itself: its postconditions hold, and what
    /// it took away from elsewhere is unknown until seen.
    fn executed(&mut self, op: usize, t: f64) {
        let plan = Arc::clone(&self.plan);
        let info = &plan.ops[op];
        let moved_stamped = self.grasp[op]
            .and_then(|g| self.world.belief(g))
            .map(|b| matches!(b.seen, Observation::Object { stamped: true, .. }))
            .unwrap_or(false);
        let mut set: Vec<usize> = Vec::new();
        for c in &info.post {
            let Some(p) = self.world.index(c.position()) else {
                continue;
            };
            let before = self.world.belief(p).map(|b| b.seen.clone());
            let now = match c {
                Condition::ObjectAt { object_type, .. } => Some(Observation::Object {
                    object_type: object_type.clone(),
                    stamped: moved_stamped
                        && info.places.first().map(String::as_str) != Some(c.position()),
                }),
                Condition::Empty { .. } => Some(Observation::Empty),
                Condition::Stamped { .. } => match before {
                    Some(Observation::Object { object_type, .. }) => Some(Observation::Object {
                        object_type,
                        stamped: true,
                    }),
                    _ => None,
                },
                Condition::NotStamped { .. } => None,
            };
            match now {
                Some(obs) => {
                    self.world.assume(p, obs, t);
                    set.push(p);
                }
                None => self.world.forget(p),
            }
        }
        for (p, seen) in &self.after[op] {
            if !set.contains(p) && self.cfg.trust_model {
                self.world.assume(*p, seen.clone(), t);
                set.push(*p);
            }
        }
        for p in &self.places[op] {
            if !set.contains(p) {
                self.world.forget(*p);
            }
        }
        let mut work = Vec::new();
        self.complete(op, How::Executed, t, &mut work);
        self.absorb(&set, t);
        let mut more = Vec::new();
        for s in work {
            if !self.progress.is_completed(s) && self.seen_done(s) {
                self.complete_with_ancestors(s, How::Observed, t, &mut more);
            }
        }
    }

    fn failed(&mut self, op: usize, reason: String, t: f64) {
        self.failures[op] += 1;
        // What was believed there was wrong: look again before anything else is decided.
        for &p in &self.places[op].clone() {
            self.world.forget(p);
        }
        if self.failures[op] >= self.cfg.max_failures && !self.given_up[op] {
            self.given_up[op] = true;
            self.given_up_at[op] = t;
            self.notes.push(Note::GaveUp {
                t,
                op,
                failures: self.failures[op],
                reason,
            });
            if !self.progress.in_i2(op) {
                self.progress.defer(op, t);
            }
        }
    }

    fn dispatchable(&self, op: usize) -> bool {
        self.mine[op] && !self.given_up[op] && !self.started[op] && !self.foreign[op]
    }

    /// When a position becomes due for another look (its belief stale, and no hand seen
    /// there just now: it would show the hand again), for the wait.
    fn due_at(&self, p: usize, now: f64) -> f64 {
        let stale = self.world.stale_at(p, now);
        let hand = self.hand_at[p].map_or(now, |h| h + self.cfg.hand_backoff_s);
        stale.max(hand)
    }

    /// When a descendant's postcondition position is worth another look for a stuck
    /// operation: once per probe interval, whatever the belief's freshness (a chain done
    /// behind the robot's back changes places the robot has no reason to think busy).
    fn probe_due_at(&self, p: usize, now: f64) -> f64 {
        let seen = self
            .world
            .belief(p)
            .map_or(f64::NEG_INFINITY, |b| b.t + self.cfg.probe_every_s);
        let hand = self.hand_at[p].map_or(now, |h| h + self.cfg.hand_backoff_s);
        seen.max(hand)
    }

    /// What the beliefs say of `op`'s preconditions, to choose what to pursue (never to
    /// dispatch: that is [`Memory::verified`]'s). A stale belief still counts when the
    /// model says its position cannot have changed since (see [`Memory::settled`]).
    /// Without that, an operation whose positions lie where people work all the time was
    /// never believed ready: its beliefs there live 2 s, its two images are further apart,
    /// and the robot watched the people instead of working (KILBRID with 2 humans: an
    /// operation free for 78 s was never dispatched).
    fn status(&self, op: usize, now: f64) -> Status {
        let mut out = Status::Active;
        for (c, &p) in self.plan.ops[op].pre.iter().zip(&self.pre_at[op]) {
            let tri = p.map_or(Tri::Unknown, |p| match self.world.condition_at(p, c, now) {
                Tri::Unknown if self.settled(op, p, c) => Tri::True,
                tri => tri,
            });
            match tri {
                Tri::False => return Status::Blocked,
                Tri::Unknown => out = Status::Unknown,
                Tri::True => {}
            }
        }
        out
    }

    /// Whether the last image of `p` showed `op`'s precondition `c` fulfilled, with no hand
    /// there since, after the last operation before `op` to touch `p` was known done: the
    /// model lets nothing but `op` itself change `p` from then on.
    fn settled(&self, op: usize, p: usize, c: &Condition) -> bool {
        // The string comparison of `fulfils` last: this runs for every stale condition of
        // the frontier at every decision.
        self.world.belief(p).is_some_and(|b| {
            b.source == Source::Image
                && self.hand_at[p].is_none_or(|h| h < b.t)
                && b.t >= self.stable_since(op, p)
                && b.seen.fulfils(c)
        })
    }

    /// Since when a position `op` has a condition at cannot have changed, until someone
    /// starts `op`: the completion of the operation that touches it last before `op` (the
    /// model orders every operation at one position), or the start.
    fn stable_since(&self, op: usize, p: usize) -> f64 {
        match self.writer_before[op].iter().find(|(q, _)| *q == p) {
            Some((_, Some(w))) => self.completed_at[*w],
            Some((_, None)) => 0.0,
            None => f64::INFINITY,
        }
    }

    /// Whether the belief at `p` verifies `op`'s precondition `c` for a dispatch now.
    fn verifies(&self, op: usize, p: usize, c: &Condition, now: f64) -> bool {
        let Some(b) = self.world.belief(p) else {
            return false;
        };
        if !b.seen.fulfils(c) || self.hand_at[p].is_some_and(|h| h >= b.t) {
            return false;
        }
        if Some(p) == self.grasp[op] {
            return b.source == Source::Image && now - b.t <= self.cfg.verify_max_age_s;
        }
        if b.source == Source::Shared {
            return false;
        }
        let fresh = self.world.is_fresh(p, now);
        if self.cfg.verify_all_in_sweep || !self.places[op].contains(&p) {
            // A position other operations may touch: seen in the images right before. Near
            // people a belief lives 2 s, less than two images far apart take; a settled
            // one cannot have changed unless `op` itself was begun, which the grasp
            // image, taken last, would show.
            b.source == Source::Image
                && self.sweep_start.is_some_and(|s| b.t >= s)
                && (fresh || (self.settled(op, p, c) && now - b.t <= self.cfg.look_budget_s))
        } else {
            b.t >= self.stable_since(op, p) && fresh
        }
    }

    /// Whether `op` may be dispatched now; see the module documentation ("Safety").
    pub fn verified(&self, op: usize, now: f64) -> bool {
        self.grasp[op].is_some()
            && self.plan.ops[op]
                .pre
                .iter()
                .zip(&self.pre_at[op])
                .all(|(c, p)| p.is_some_and(|p| self.verifies(op, p, c, now)))
            && self.unresolved(op, now).is_empty()
    }

    /// Where to look to tell `op`'s preconditions from a later state that looks the same.
    ///
    /// A position can show the same thing twice in a correct execution: a part waits at a
    /// station to be stamped, is stamped and taken away, and the next part of the same type
    /// waits there. Seeing "a part, not stamped" then does not prove that `op` (stamping the
    /// first part) is still to do: the robot that took it for so once stamped the second
    /// part as the first one's operation, and the second one's operation was never done
    /// under its name (regression `a_repeated_state_is_not_taken_for_an_earlier_one`).
    /// So for each such position, one of the operations that lead from `op`'s state to
    /// its look-alike must be seen not done elsewhere: a precondition of it still holding
    /// at another of its places, or a postcondition there still false, in the current
    /// sweep. Returns those other places when no such sighting exists yet (empty: none
    /// needed, or found).
    fn unresolved(&self, op: usize, now: f64) -> Vec<usize> {
        let mut look = Vec::new();
        if !self.others_seen {
            return look;
        }
        for &p in self.pre_at[op].iter().flatten() {
            let steps = &self.chain[p];
            // The state `op` needs at `p` is the one right before its first effect there.
            let Some(first) = steps.iter().position(|s| s.op == Some(op)) else {
                continue;
            };
            let Some(i) = first.checked_sub(1) else {
                continue;
            };
            let Some(j) = (first..steps.len()).find(|&j| steps[j].top == steps[i].top) else {
                continue;
            };
            let between: Vec<usize> = steps[first..=j].iter().filter_map(|s| s.op).collect();
            let mut places = Vec::new();
            let proven = between.iter().any(|&w| {
                let info = &self.plan.ops[w];
                let pre = info
                    .pre
                    .iter()
                    .zip(&self.pre_at[w])
                    .map(|(c, q)| (c, q, true));
                let post = info
                    .post
                    .iter()
                    .zip(&self.post_at[w])
                    .map(|(c, q)| (c, q, false));
                pre.chain(post).any(|(c, &q, holds)| {
                    let Some(q) = q.filter(|&q| q != p) else {
                        return false;
                    };
                    places.push(q);
                    self.world.belief(q).is_some_and(|b| {
                        b.source == Source::Image
                            && self.sweep_start.is_some_and(|s| b.t >= s)
                            && self.world.is_fresh(q, now)
                            && b.seen.fulfils(c) == holds
                            && !b.seen.is_unknown()
                    })
                })
            });
            if !proven {
                for q in places {
                    if !look.contains(&q) {
                        look.push(q);
                    }
                }
            }
        }
        look
    }

    /// Positions whose beliefs do not yet verify `op`, the grasp position last.
    fn to_verify(&self, op: usize, now: f64) -> Vec<usize> {
        let grasp = self.grasp[op];
        let mut out: Vec<usize> = Vec::new();
        for (c, &p) in self.plan.ops[op].pre.iter().zip(&self.pre_at[op]) {
            let Some(p) = p else {
                continue;
            };
            if Some(p) != grasp && !out.contains(&p) && !self.verifies(op, p, c, now) {
                out.push(p);
            }
        }
        for q in self.unresolved(op, now) {
            if Some(q) != grasp && !out.contains(&q) {
                out.push(q);
            }
        }
        out.extend(grasp);
        out
    }

    /// How much the robot wants to do `op` now, in seconds of robot time (higher is better):
    /// the critical path (times the model's capability weight) minus the travel to it,
    /// minus being where humans work, minus being of a kind the humans were seen doing,
    /// plus the branch bias, plus being verified already.
    pub fn score(&self, op: usize, now: f64) -> f64 {
        let w = &self.cfg.weights;
        let info = &self.plan.ops[op];
        let travel = self.travel(op);
        let reach = 2.0 * self.cfg.ageing.near_m;
        let near = self.places[op]
            .iter()
            .filter_map(|&p| {
                self.world
                    .nearest_recent_activity(self.world.point(p), reach, now)
            })
            .fold(f64::INFINITY, f64::min);
        let near_pen = if near < reach {
            w.near_human * (1.0 - near / reach)
        } else {
            0.0
        };
        info.capability * w.critical * self.critical[op]
            - travel
            - near_pen
            - w.human_kind * self.human_share(op)
            + if self.after_last_completed(op) {
                w.branch
            } else {
                0.0
            }
            + if self.verified(op, now) {
                w.verified
            } else {
                0.0
            }
    }

    /// Seconds of arm travel to where `op` starts, as [`Memory::score`] counts it.
    fn travel(&self, op: usize) -> f64 {
        let at = self.grasp[op].map_or(self.arm, |g| self.world.point(g));
        self.arm.distance(at) / self.cfg.speed_hint.max(1e-3)
    }

    /// An upper bound of [`Memory::score`] for an operation not verified (not even believed
    /// ready): all of it but the penalty for people nearby, whose nearest-activity queries
    /// are most of a decision's time (plus a hair for the order of the additions).
    fn unverified_score_bound(&self, op: usize) -> f64 {
        let w = &self.cfg.weights;
        self.plan.ops[op].capability * w.critical * self.critical[op]
            - self.travel(op)
            - w.human_kind * self.human_share(op)
            + if self.after_last_completed(op) {
                w.branch
            } else {
                0.0
            }
            + 1e-9
    }

    /// The share of operations of `op`'s kind the humans were seen doing (smoothed).
    fn human_share(&self, op: usize) -> f64 {
        let (others, mine) = self.kinds[self.kind_of[op]];
        f64::from(others) / f64::from(others + mine + 1)
    }

    /// Whether the robot works alone, as far as it can tell: it has completed something and
    /// seen nothing done by anyone else. Until something is done it cannot tell: the first
    /// operation is the one most often lost.
    fn alone(&self) -> bool {
        !self.others_seen && self.last_completed.is_some()
    }

    /// Whether `op` succeeds the operation completed last (the paper's branch bias).
    fn after_last_completed(&self, op: usize) -> bool {
        self.last_completed
            .is_some_and(|l| self.plan.ops[l].succ.contains(&op))
    }

    /// Whether no hand was seen at `p` within the hand backoff: a picture now would not
    /// just show the hand again.
    fn hand_clear(&self, p: usize, now: f64) -> bool {
        self.hand_at[p].is_none_or(|h| now - h >= self.cfg.hand_backoff_s)
    }

    /// The positions of the best candidate after `op` (among those with a place near one of
    /// `op`'s `targets`) that a verification of `op` does not show already: where a person
    /// who takes `op` first leaves the robot its next choice. Shown in the same images
    /// ([`Memory::view`]), they let the sweep go on for that one when `op` is lost, with
    /// no image more.
    ///
    /// One candidate's, not every candidate's: the positions of all that are ready are
    /// where people reach next, and a camera widened to show them all sat among their
    /// hands (palletizing with 2 humans, 400 seeds: near people 1.10 x paper instead of
    /// 0.97, for no shorter makespan).
    fn fallback(&self, op: usize, s: &mut Scratch, now: f64, targets: &[usize]) -> Vec<Point> {
        // Alone, there is nobody to lose `op` to, and a widened image costs travel (0
        // humans, 20 seeds: assembly 1.33 -> 1.38 x oracle).
        if self.alone() {
            return Vec::new();
        }
        let w = &self.cfg.weights;
        // Only one whose places an image of this verification could show with its own.
        let fov = &self.cfg.fov;
        let near_targets = |o: &&usize| {
            **o != op
                && self.pre_at[**o].iter().flatten().any(|&p| {
                    let q = self.world.point(p);
                    targets
                        .iter()
                        .any(|&t| fov.fit_together(q, self.world.point(t)))
                })
        };
        // Bounded as in the choice itself: scoring every candidate's nearest-activity
        // queries made a decision 10 % slower (10,000 operations, 2 humans).
        let bound = |o: usize| self.unverified_score_bound(o);
        s.alts.clear();
        let active = s.active.iter().filter(near_targets);
        s.alts.extend(active.map(|&o| (o, bound(o) + w.verified)));
        let unknown = s.unknown.iter().filter(near_targets);
        s.alts.extend(unknown.map(|&o| (o, bound(o) - w.unknown)));
        let discount = |o: usize| {
            if s.unknown.contains(&o) {
                w.unknown
            } else {
                0.0
            }
        };
        let best = best_bounded(&mut s.alts, None, |o| self.score(o, now) - discount(o));
        let Some((next, _)) = best else {
            return Vec::new();
        };
        let mut out: Vec<Point> = Vec::new();
        for &p in self.pre_at[next].iter().flatten() {
            let q = self.world.point(p);
            if !targets.contains(&p) && !out.contains(&q) {
                out.push(q);
            }
        }
        out
    }

    /// Adds to `also` where the operations someone else began have most likely ended by
    /// now: begun [`MemoryConfig::begun_shown_after_s`] ago (or their duration hint, if
    /// longer). An image of a verification then also shows them when it can at no further
    /// image, and the robot learns they are done without a look of its own, so that what
    /// follows them is its to choose sooner (the lid of a bottle a person put onto the
    /// pallet). Not the runs' ends: the time from the last completion to the end of a run
    /// did not change (200 seeds, palletizing with 1 human: 0.71 s and 0.70 s).
    fn likely_done(&self, now: f64, also: &mut Vec<Point>) {
        let after = self.cfg.begun_shown_after_s;
        self.ends_of_begun(|b| self.begun_for(b, after, 1.0, now), also);
    }

    /// Adds to `out`, once each, where the operations someone else began and `which`
    /// picks end.
    fn ends_of_begun(&self, which: impl Fn(usize) -> bool, out: &mut Vec<Point>) {
        for &b in &self.begun {
            if which(b) {
                for &p in self.post_at[b].iter().flatten() {
                    let q = self.world.point(p);
                    if !out.contains(&q) {
                        out.push(q);
                    }
                }
            }
        }
    }

    /// Whether `op`, begun by someone else, is taken for done: [`Memory::begun_for`]'s
    /// bound passed since it was seen begun, or since an image last showed it unfinished
    /// (see `Memory::unfinished_at`). Counted from its beginning alone, a robot slow to
    /// put down (`release_s` 25 s) still held its part when the other robot took its
    /// operation for done, read the empty station as the part taken away again, and
    /// loaded the next part there.
    fn overdue(&self, op: usize, now: f64) -> bool {
        let Some(began) = self.started_at[op] else {
            return false;
        };
        let since = self.unfinished_at[op].map_or(began, |u| u.max(began));
        let at_least = self.cfg.begun_done_after_s;
        let after = self.plan.ops[op]
            .expected_s
            .map_or(at_least, |d| at_least.max(3.0 * d));
        now - since >= after
    }

    /// Whether `op`, seen begun by someone else, was seen so at least `at_least` seconds
    /// before `now`, and at least `hints` times its duration hint, if it has one.
    fn begun_for(&self, op: usize, at_least: f64, hints: f64, now: f64) -> bool {
        let after = self.plan.ops[op]
            .expected_s
            .map_or(at_least, |d| at_least.max(hints * d));
        self.started_at[op].is_some_and(|t| now - t >= after)
    }

    /// Where the robot's other candidates start and where the operations someone else
    /// began end, less `also`: what a verification image of `op` shows last, when it can
    /// at little more travel (see [`MemoryConfig::glance_detour_m`]). Only those an image
    /// of `targets` could show, and nothing while the robot works alone, as for
    /// [`Memory::fallback`]. `op`'s own targets may be among them: one that the plan's
    /// next image would show, shown in this one, spares that image.
    fn glance(&self, op: usize, s: &Scratch, targets: &[usize], also: &[Point]) -> Vec<Point> {
        if self.cfg.glance_detour_m <= 0.0 || self.alone() {
            return Vec::new();
        }
        let fov = &self.cfg.fov;
        let targets: Vec<Point> = targets.iter().map(|&t| self.world.point(t)).collect();
        let near = |q: &Point| targets.iter().any(|&t| fov.fit_together(*q, t));
        let mut ends: Vec<Point> = Vec::new();
        self.ends_of_begun(|_| true, &mut ends);
        let starts = s.active.iter().chain(&s.unknown).filter(|&&c| c != op);
        let starts = starts.flat_map(|&c| self.pre_at[c].iter().flatten());
        let mut out: Vec<Point> = Vec::new();
        // Near ones only, before the duplicates go: a large task has hundreds of candidates.
        for q in starts.map(|&p| self.world.point(p)).chain(ends) {
            if near(&q) && !also.contains(&q) && !out.contains(&q) {
                out.push(q);
            }
        }
        out
    }

    /// `pose` (showing `keep`) widened to also show as many points of `glance` as it can
    /// (see [`views::widen`]), when the camera's way from the arm through the image to
    /// `next` is then at most [`MemoryConfig::glance_detour_m`] longer than through
    /// `plain`, the image of its targets alone; `pose` and `keep` themselves otherwise.
    fn glance_too(
        &self,
        plain: Point,
        (pose, keep): (Point, Vec<Point>),
        glance: &[Point],
        next: Option<Point>,
    ) -> (Point, Vec<Point>) {
        if glance.is_empty() {
            return (pose, keep);
        }
        let (wider, shown) = views::widen(pose, &keep, glance, &self.cfg.fov, &self.robot);
        let way = |p: Point| {
            let q = self.on_the_way(p, next);
            self.arm.distance(q) + next.map_or(0.0, |n| q.distance(n))
        };
        if way(wider) - way(plain) <= self.cfg.glance_detour_m {
            (wider, shown)
        } else {
            (pose, keep)
        }
    }

    /// The next image of a plan covering `targets`; `last` (if given) is covered by the
    /// final image of the plan (the verification image must be the one right before the
    /// dispatch). The image also shows as many points of `also` as it can (see
    /// [`views::widen`]), then, near the run's end, of where others' begun operations end
    /// (`Memory::widen_at_the_end`), then of `glance` if that costs little travel (see
    /// [`Memory::glance_too`]), and keeps clear of `hot` (see [`Memory::clear_of`]).
    fn view(
        &self,
        targets: &[usize],
        last: Option<usize>,
        hot: &[Point],
        also: &[Point],
        glance: &[Point],
    ) -> Option<SensorOp> {
        if targets.is_empty() {
            return None;
        }
        let points: Vec<Point> = targets.iter().map(|&p| self.world.point(p)).collect();
        let mut plan = views::plan(&points, self.arm, &self.cfg.fov, &self.robot);
        if let Some(g) = last.and_then(|g| targets.iter().position(|&p| p == g)) {
            if plan.len() == 1 && plan[0].covers == [g] {
                // Alone: centred on the grasp position, where the arm goes next anyway.
                plan[0].pose = self.robot.camera_over(points[g]);
            }
            views::end_with(&mut plan, g);
        }
        let first = plan.first()?;
        let keep: Vec<Point> = first.covers.iter().map(|&i| points[i]).collect();
        // Where the camera goes after this image: the next one, or the grasp.
        let next = match (plan.get(1), last) {
            (Some(v), _) => Some(v.pose),
            (None, Some(g)) => Some(self.world.point(g)),
            (None, None) => None,
        };
        let (pose, keep) = views::widen(first.pose, &keep, also, &self.cfg.fov, &self.robot);
        let widened = self.widen_at_the_end(pose, keep);
        let (pose, keep) = self.glance_too(first.pose, widened, glance, next);
        let pose = self.on_the_way(pose, next);
        let pose = self.clear_way(pose, next);
        // The grasp image too keeps clear of people, though the arm goes to the grasp right
        // after: left centred, it showed the tray of the assembly example with a hand in
        // the next row, and the 0.1 m more travel did not make runs longer (palletizing
        // with 2 humans: near people 0.97 -> 0.92 x paper, makespan 1.24 -> 1.25 x
        // oracle, 400 seeds).
        Some(self.sensor_op(self.clear_of(pose, &keep, hot)))
    }

    /// `pose` moved, keeping `keep` in view, to also show where the operations someone else
    /// began end, as many as one image can, once the run is near its end (see
    /// [`MemoryConfig::endgame_ops`]); `pose` and `keep` themselves before that.
    fn widen_at_the_end(&self, pose: Point, keep: Vec<Point>) -> (Point, Vec<Point>) {
        let not_begun = self.progress.remaining().saturating_sub(self.begun.len());
        if self.begun.is_empty() || not_begun > self.cfg.endgame_ops {
            return (pose, keep);
        }
        // However recently begun: every begun one's.
        let mut ends: Vec<Point> = Vec::new();
        self.ends_of_begun(|_| true, &mut ends);
        views::widen(pose, &keep, &ends, &self.cfg.fov, &self.robot)
    }

    /// `pose` slid to shorten the camera's way to `next`, still showing every task
    /// position it shows (see [`views::on_the_way`]): keeping only the targets lost the
    /// others it showed, and the robot took more images to see them again (stamping with 1
    /// human, 1,000 seeds: 1.153 x oracle instead of 1.090).
    fn on_the_way(&self, pose: Point, next: Option<Point>) -> Point {
        let Some(to) = next else {
            return pose;
        };
        let shown = self.shown_from(pose);
        views::on_the_way(pose, &shown, self.arm, to, &self.cfg.fov, &self.robot)
    }

    /// `pose` slid, still showing every task position it shows, so that the camera's way
    /// to it and on to `next` keeps clear of where people work (see
    /// [`views::clear_way`]): the places a hand was seen at, or someone was seen at work
    /// at, within [`MemoryConfig::hand_recent_s`].
    fn clear_way(&self, pose: Point, next: Option<Point>) -> Point {
        if self.cfg.near_way_weight <= 0.0 {
            return pose;
        }
        let since = self.t - self.cfg.hand_recent_s;
        let clear = self.cfg.ageing.near_m;
        // Only the hands any way through the image's window could pass: a large cell has
        // people at work far from it.
        let (dx, dy) = (
            2.0 * self.cfg.fov.half_x + clear,
            2.0 * self.cfg.fov.half_y + clear,
        );
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in [Some(self.arm), Some(pose), next].into_iter().flatten() {
            (x0, x1) = (x0.min(p.x - dx), x1.max(p.x + dx));
            (y0, y1) = (y0.min(p.y - dy), y1.max(p.y + dy));
        }
        let at: Vec<Point> = self
            .world
            .active_since(since)
            .map(|p| self.world.point(p))
            .filter(|h| h.x >= x0 && h.x <= x1 && h.y >= y0 && h.y <= y1)
            .collect();
        if at.is_empty() {
            return pose;
        }
        let hands = views::Hands {
            at: &at,
            clear,
            weight: self.cfg.near_way_weight,
        };
        // What the image shows only when it may move: most ways pass near no one.
        if hands.near_way(self.arm, pose, next) <= 1e-12 {
            return pose;
        }
        let shown = self.shown_from(pose);
        views::clear_way(
            pose,
            &shown,
            self.arm,
            next,
            &hands,
            &self.cfg.fov,
            &self.robot,
        )
    }

    /// Every task position an image from `pose` shows.
    fn shown_from(&self, pose: Point) -> Vec<Point> {
        self.world
            .within(pose, &self.cfg.fov)
            .into_iter()
            .map(|p| self.world.point(p))
            .collect()
    }

    /// `pose` slid, keeping `keep` in view, away from the places in `hot` it does not have
    /// to show (see [`views::shy`]): a person reaching for the object next to the one the
    /// robot looks at then has no camera at their hand.
    fn clear_of(&self, pose: Point, keep: &[Point], hot: &[Point]) -> Point {
        if hot.is_empty() || self.cfg.clear_of_people_m <= 0.0 {
            return pose;
        }
        views::shy(
            pose,
            keep,
            hot,
            self.cfg.clear_of_people_m,
            self.cfg.clear_of_people_max_slide_m,
            &self.cfg.fov,
            &self.robot,
        )
    }

    /// The points of those `targets` an image at `pose` shows.
    fn shown(&self, pose: Point, targets: &[usize]) -> Vec<Point> {
        targets
            .iter()
            .map(|&p| self.world.point(p))
            .filter(|&q| self.cfg.fov.covers(pose, q))
            .collect()
    }

    /// The poses of a tour covering `targets`, nearest first; `None` if none shows any.
    fn tour_for(&self, targets: &[usize]) -> Option<Vec<Point>> {
        let points: Vec<Point> = targets.iter().map(|&p| self.world.point(p)).collect();
        let plan = views::plan(&points, self.arm, &self.cfg.fov, &self.robot);
        (!plan.is_empty()).then(|| plan.into_iter().map(|v| v.pose).collect())
    }

    /// The most wanted targets that one tour can see within [`MemoryConfig::look_budget_s`]
    /// (estimated from straight travel between them): a tour longer than a belief lives
    /// would find its first images stale by its end, and no operation would ever have all
    /// its preconditions believed at once (seen on tasks whose places lie metres apart).
    fn within_look_budget(&self, wanted: impl Iterator<Item = usize>) -> Vec<usize> {
        let mut at = self.arm;
        let mut cost = 0.0;
        let mut kept = Vec::new();
        for p in wanted {
            let point = self.world.point(p);
            cost += self.cfg.capture_hint_s + at.distance(point) / self.cfg.speed_hint;
            if cost > self.cfg.look_budget_s && !kept.is_empty() {
                break;
            }
            at = point;
            kept.push(p);
        }
        kept
    }

    /// An image at `pose`, asking perception for every task position it shows.
    fn sensor_op(&self, pose: Point) -> SensorOp {
        let positions = self
            .world
            .within(pose, &self.cfg.fov)
            .into_iter()
            .map(|p| self.world.id(p).to_string())
            .collect();
        SensorOp {
            camera: pose,
            positions,
        }
    }

    /// Descendants of `op` (up to the probe depth) whose postconditions would prove it done.
    fn probes(&self, op: usize) -> Vec<usize> {
        let mut level = self.plan.ops[op].succ.clone();
        let mut found: Vec<usize> = Vec::new();
        for _ in 0..self.cfg.probe_depth {
            let mut next = Vec::new();
            for d in level {
                if found.contains(&d) || self.progress.is_completed(d) {
                    continue;
                }
                if found.len() >= self.cfg.max_probes {
                    break;
                }
                found.push(d);
                next.extend(self.plan.ops[d].succ.iter().copied());
            }
            level = next;
        }
        found.retain(|&d| self.plan.ops[d].evidence.always);
        found
    }

    fn decide(&mut self) -> Command {
        let mut scratch = std::mem::take(&mut self.scratch);
        let command = self.decide_with(&mut scratch);
        scratch.clear();
        self.scratch = scratch;
        command
    }

    fn decide_with(&mut self, s: &mut Scratch) -> Command {
        let now = self.t;
        self.world.prune(now);
        if self.progress.all_completed() {
            self.state = State::Finished;
            return Command::Finished;
        }
        // Completed ones leave the list here: kept, they made every decision scan every
        // operation ever seen begun (100,000-operation runs with humans).
        let progress = &self.progress;
        self.begun.retain(|&o| !progress.is_completed(o));
        let overdue: Vec<usize> = self
            .begun
            .iter()
            .copied()
            // An operation known to take long (a duration hint) is given three times its
            // duration before it is taken for done.
            .filter(|&o| self.overdue(o, now))
            .collect();
        if !overdue.is_empty() {
            self.begun.retain(|o| !overdue.contains(o));
            let mut work = Vec::new();
            for o in overdue {
                self.complete_with_ancestors(o, How::Observed, now, &mut work);
            }
            let changed: Vec<usize> = work.iter().flat_map(|&o| self.places[o].clone()).collect();
            self.absorb(&changed, now);
            if self.progress.all_completed() {
                self.state = State::Finished;
                return Command::Finished;
            }
        }
        let cap = self.cfg.max_candidates.max(1);
        s.frontier.extend(self.progress.i1().take(cap));
        s.frontier.extend(self.progress.i2().take(cap));
        // `s.unknown`: not believed ready nor blocked, worth its images when it would be
        // the best. `s.look`: positions to look at, most wanted first (by the best score of
        // an op needing it).
        let mut next_due = f64::INFINITY;
        for &o in &s.frontier {
            let status = if self.started[o] || self.foreign[o] {
                Status::Blocked
            } else {
                self.status(o, now)
            };
            let value = self.critical[o];
            match status {
                Status::Active => {
                    self.blocked_since[o] = None;
                    // Given up, and still waiting for someone after a while: nobody else
                    // is doing it (no people, or they leave it), so try again, afresh. The
                    // stall detector bounds this if the gripper never succeeds.
                    if self.given_up[o]
                        && now - self.given_up_at[o] >= self.cfg.retry_given_up_after_s
                    {
                        self.given_up[o] = false;
                        self.failures[o] = 0;
                    }
                    if self.progress.in_i2(o) && !self.given_up[o] {
                        self.progress.retry(o, now);
                    }
                    if self.dispatchable(o) {
                        s.active.push(o);
                        continue;
                    }
                }
                Status::Blocked => {
                    if self.progress.in_i1(o) {
                        self.progress.defer(o, now);
                    }
                    let since = *self.blocked_since[o].get_or_insert(now);
                    // Someone is at it: its places age as a human's work place.
                    for &p in &self.places[o] {
                        self.world.mark_activity(p, now);
                    }
                    if now - since >= self.cfg.probe_after_s {
                        for d in self.probes(o) {
                            for &p in &self.post_at[d] {
                                if let Some(p) = p {
                                    let due = self.probe_due_at(p, now);
                                    if due <= now {
                                        s.look.want(p, value * 0.5);
                                    } else {
                                        next_due = next_due.min(due);
                                        // Watched too when there is nothing to do: the
                                        // end of the chain is where the part shows up
                                        // (stamping with 1 human, 1,000 seeds: 1.17 ->
                                        // 1.16 x oracle).
                                        s.watched.push((p, due));
                                    }
                                }
                            }
                        }
                    }
                }
                Status::Unknown => {
                    let quiet = self.pre_at[o]
                        .iter()
                        .flatten()
                        .all(|&p| self.hand_clear(p, now));
                    if self.dispatchable(o) && quiet {
                        s.unknown.push(o);
                    }
                }
            }
            // Unknown, blocked, or not the robot's to do: watch its conditions. Of one
            // someone else has begun, only the postconditions not seen fulfilled yet: its
            // preconditions will not come back, and a postcondition seen fulfilled counts
            // for its completion whatever its age ([`Memory::seen_done`]). Watched, they
            // kept the robot looking at the stamping example's empty inputs while the
            // last part was put away (stamping with 2 humans: 1.17 -> 1.08 x oracle).
            let begun = self.started[o];
            let skip = if begun { self.pre_at[o].len() } else { 0 };
            let conditions = self.pre_at[o].iter().chain(&self.post_at[o]).enumerate();
            for (k, &p) in conditions.skip(skip) {
                let Some(p) = p else {
                    continue;
                };
                if begun {
                    let c = &self.plan.ops[o].post[k - skip];
                    if self.world.belief(p).is_some_and(|b| b.seen.fulfils(c)) {
                        continue;
                    }
                }
                let fresh = self.world.is_fresh(p, now);
                if !fresh && self.hand_clear(p, now) {
                    s.look.want(p, value);
                } else if !fresh || status == Status::Blocked {
                    let due = self.due_at(p, now);
                    next_due = next_due.min(due);
                    s.watched.push((p, due));
                }
            }
        }
        // Stay with the operation being verified while it is still active: scores depend on
        // where the camera is, so re-choosing after every image can make the robot start a
        // new sweep for a new favourite forever and never dispatch (seen on a 10,000-op
        // palletizing task, where places lie metres apart). One not yet known ready is
        // kept only while its sweep is young: pictures that never make it ready must not
        // hold the robot forever.
        let sweep_young = self
            .sweep_start
            .is_none_or(|s| now - s <= self.cfg.look_budget_s);
        let kept = self
            .verifying
            .filter(|v| s.active.contains(v) || (sweep_young && s.unknown.contains(v)))
            .map(|v| (v, 0.0));
        // An operation not yet known ready is looked at first when it would beat every
        // one that is (less what finding it not ready would cost): the robot otherwise
        // took whatever it happened to know ready, and left the critical path to chance
        // (KILBRID with 2 humans: a task with 172 s of work behind it waited while the
        // robot did one with 78 s).
        let best = kept.or_else(|| {
            let w = &self.cfg.weights;
            let known = s
                .active
                .iter()
                .map(|&o| (o, self.score(o, now)))
                .max_by(by_score);
            // The score without its penalties bounds it (nearest-activity queries are most
            // of a decision's time).
            s.bounded.extend(
                s.unknown
                    .iter()
                    .map(|&o| (o, self.unverified_score_bound(o) - w.unknown)),
            );
            best_bounded(&mut s.bounded, known, |o| self.score(o, now) - w.unknown)
        });
        if let Some((o, _)) = best {
            if self.verifying != Some(o) {
                // The operation this sweep was verifying was lost (someone took its object,
                // or began it): the sweep's images are exactly as old for the next choice
                // as they would have been for that one, so they go on counting instead of
                // the robot starting over. With [`Memory::fallback`]'s positions in them,
                // the next choice is then often verified by the image that lost the first
                // (assembly with 2 humans: 1.18 -> 1.14 x oracle).
                let lost = self
                    .verifying
                    .is_some_and(|v| !s.active.contains(&v) && !s.unknown.contains(&v));
                if !(lost && sweep_young) {
                    self.sweep_start = Some(now);
                }
                self.verifying = Some(o);
            }
            if self.verified(o, now) {
                self.state = State::Executing { op: o };
                self.sweep_start = None;
                self.verifying = None;
                self.tour.clear();
                return Command::Execute { op: o };
            }
            let targets = self.to_verify(o, now);
            self.find_hot(s, now);
            let mut also = self.fallback(o, s, now, &targets);
            self.likely_done(now, &mut also);
            let glance = self.glance(o, s, &targets, &also);
            if let Some(sense) = self.view(&targets, self.grasp[o], &s.hot, &also, &glance) {
                return self.sense(sense);
            }
        }
        // Looking around, not verifying: a later verification starts a fresh sweep.
        self.verifying = None;
        self.sweep_start = None;
        // Stable: equal values keep the frontier's order, so one operation's places stay
        // together and the budget below keeps whole operations.
        s.look.list.sort_by(|a, b| b.1.total_cmp(&a.1));
        let targets = self.within_look_budget(s.look.list.iter().map(|&(p, _)| p));
        if !targets.is_empty() {
            self.find_hot(s, now);
        }
        // Finish the tour planned before (so that every target of it is seen before the
        // first ones, soon due again, are looked at again), skipping images that would
        // show nothing wanted any more; then plan a new tour.
        while !self.tour.is_empty() {
            let pose = self.tour.remove(0);
            let shown = self.shown(pose, &targets);
            if !shown.is_empty() {
                let pose = self.on_the_way(pose, self.tour.first().copied());
                let pose = self.clear_of(pose, &shown, &s.hot);
                let sense = self.sensor_op(pose);
                return self.sense(sense);
            }
        }
        if let Some(mut tour) = self.tour_for(&targets) {
            let first = tour.remove(0);
            self.tour = tour;
            // Waiting only to see others finish the last operations, the camera goes on
            // nowhere after its image: taken from the nearest pose that shows the same, it
            // sees them done sooner. Not while there is more to come: sooner images then
            // meant more images of people's hands (stamping with 2 humans, 1,000 seeds:
            // near people 1.005 -> 1.06 x `paper`). 10,000 seeds: assembly with 1 human
            // 1.157 -> 1.151 x oracle, stamping with 2 humans 1.067 -> 1.057.
            let next = self.tour.first().copied();
            let next = next.or_else(|| self.only_others_left(s).then_some(self.arm));
            let pose = self.on_the_way(first, next);
            let pose = self.clear_of(pose, &self.shown(first, &targets), &s.hot);
            let sense = self.sensor_op(pose);
            return self.sense(sense);
        }
        if s.active.is_empty() {
            match self.idle_look(s, now) {
                Ok(sense) => return self.sense(sense),
                Err(again) => next_due = next_due.min(again),
            }
        }
        let wait = (next_due - now).clamp(self.cfg.min_wait_s, self.cfg.max_wait_s);
        self.state = State::Waiting;
        self.sweep_start = None;
        self.verifying = None;
        Command::Wait { max_s: wait }
    }

    /// With nothing to do: an image of the watched position due first among those not
    /// seen for [`MemoryConfig::idle_look_after_s`], moved to show as many other watched
    /// ones as it can and to keep clear of people; else when the first of them may be
    /// looked at again.
    fn idle_look(&self, s: &mut Scratch, now: f64) -> Result<SensorOp, f64> {
        let mut again = f64::INFINITY;
        let mut first: Option<(usize, f64)> = None;
        for &(p, due) in &s.watched {
            // A hand hides the position, so its image leaves no belief: it counts as a look.
            let seen = match (self.world.belief(p).map(|b| b.t), self.hand_at[p]) {
                (Some(b), Some(h)) => Some(b.max(h)),
                (b, h) => b.or(h),
            };
            let at = seen.map_or(now, |t| t + self.cfg.idle_look_after_s);
            if at > now {
                again = again.min(at);
            } else if first.is_none_or(|(_, d)| due < d) {
                first = Some((p, due));
            }
        }
        let Some((p, _)) = first else {
            return Err(again);
        };
        let Some(&pose) = self.tour_for(&[p]).as_ref().and_then(|t| t.first()) else {
            return Err(again);
        };
        self.find_hot(s, now);
        let keep = self.shown(pose, &[p]);
        // Once each: a position watched for two operations would count twice in the
        // choice of pose.
        let mut also: Vec<Point> = Vec::with_capacity(s.watched.len());
        for &(q, _) in &s.watched {
            let q = self.world.point(q);
            if !also.contains(&q) {
                also.push(q);
            }
        }
        let (pose, keep) = views::widen(pose, &keep, &also, &self.cfg.fov, &self.robot);
        Ok(self.sensor_op(self.clear_of(pose, &keep, &s.hot)))
    }

    /// Fills `s.hot` with where people are likely to put a hand next: the places of what
    /// they may start (anything ready), of what they have begun (the object in hand goes
    /// there next), and where a hand was seen lately. Only before an image that may keep
    /// clear of them: built at every decision, it made one 10 % slower (100,000
    /// operations, 2 humans).
    fn find_hot(&self, s: &mut Scratch, now: f64) {
        if !self.others_seen || !s.hot.is_empty() {
            return;
        }
        let begun = s.frontier.iter().filter(|&&o| self.started[o]);
        for &o in s.active.iter().chain(&s.unknown).chain(begun) {
            s.hot
                .extend(self.places[o].iter().map(|&p| self.world.point(p)));
        }
        let since = now - self.cfg.hand_recent_s;
        s.hot
            .extend(self.world.active_since(since).map(|p| self.world.point(p)));
    }

    /// Whether every operation not completed is one someone else has begun (or another
    /// robot has claimed): all that is left is to see them done.
    fn only_others_left(&self, s: &Scratch) -> bool {
        s.frontier.len() == self.progress.remaining()
            && s.frontier
                .iter()
                .all(|&o| self.started[o] || self.foreign[o])
    }

    fn sense(&mut self, op: SensorOp) -> Command {
        if self.sweep_start.is_none() {
            self.sweep_start = Some(self.t);
        }
        self.state = State::Sensing { pose: op.camera };
        Command::Sense(op)
    }
}

/// The lists of one decision, kept from one to the next with their capacity: built afresh,
/// allocating and hashing them took a third of a decision's time (10,000 operations, 2
/// humans, measured with callgrind).
#[derive(Debug, Default)]
struct Scratch {
    frontier: Vec<usize>,
    /// Frontier operations believed ready.
    active: Vec<usize>,
    /// Frontier operations not believed ready nor blocked.
    unknown: Vec<usize>,
    /// `unknown` with the bound of its score, taken out best first.
    bounded: Vec<(usize, f64)>,
    /// The candidates for [`Memory::fallback`] with the bound of their score.
    alts: Vec<(usize, f64)>,
    look: Wanted,
    /// Positions watched for others' progress but not due for a look yet, each with when
    /// it is due.
    watched: Vec<(usize, f64)>,
    /// Where people are likely to put a hand next.
    hot: Vec<Point>,
}

impl Scratch {
    /// Empty for the next decision; the capacity stays.
    fn clear(&mut self) {
        self.frontier.clear();
        self.active.clear();
        self.unknown.clear();
        self.bounded.clear();
        self.alts.clear();
        self.look.clear();
        self.watched.clear();
        self.hot.clear();
    }
}

/// Orders `(operation, score)` pairs: the higher score wins, ties go to the lower index
/// (file order).
fn by_score(a: &(usize, f64), b: &(usize, f64)) -> Ordering {
    a.1.total_cmp(&b.1).then(b.0.cmp(&a.0))
}

/// The best of `best` and the candidates in `bounded` (each with an upper bound of its
/// `score`), which are taken out best bound first and scored only while their bound can
/// still reach the best so far: the same choice as scoring them all. Taken out rather than
/// sorted: the search mostly ends after one or two, and sorting them all was a sixth of a
/// decision.
fn best_bounded(
    bounded: &mut Vec<(usize, f64)>,
    mut best: Option<(usize, f64)>,
    mut score: impl FnMut(usize) -> f64,
) -> Option<(usize, f64)> {
    while let Some(i) = (0..bounded.len()).max_by(|&i, &j| by_score(&bounded[i], &bounded[j])) {
        let (o, bound) = bounded.swap_remove(i);
        if best.is_some_and(|b| bound < b.1) {
            break;
        }
        let c = (o, score(o));
        if best.is_none_or(|b| by_score(&c, &b).is_gt()) {
            best = Some(c);
        }
    }
    best
}

/// Positions to look at, in the order first wanted, each with the best value of an
/// operation wanting it; found by position in O(1) (a linear search made a decision grow
/// with the square of the frontier), through a slot per position rather than a hash map.
#[derive(Debug, Default)]
struct Wanted {
    list: Vec<(usize, f64)>,
    /// Per position: its index in `list`, or `usize::MAX`; grown on demand.
    slot: Vec<usize>,
}

impl Wanted {
    fn want(&mut self, p: usize, value: f64) {
        if p >= self.slot.len() {
            self.slot.resize(p + 1, usize::MAX);
        }
        match self.slot[p] {
            usize::MAX => {
                self.slot[p] = self.list.len();
                self.list.push((p, value));
            }
            i => self.list[i].1 = self.list[i].1.max(value),
        }
    }

    /// Only the slots used are reset: a decision touches a few dozen positions of many
    /// thousands.
    fn clear(&mut self) {
        for &(p, _) in &self.list {
            self.slot[p] = usize::MAX;
        }
        self.list.clear();
    }
}

/// A topological order, the rank of each operation in it, and the longest path from each
/// to the goal, in typical operations: the duration hints over their mean where the model
/// gives them (on a critical path a 40 s task is not worth a 3 s one), else 1 an operation.
fn order_and_critical(plan: &Plan) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let n = plan.len();
    let mut indeg: Vec<usize> = plan.ops.iter().map(|o| o.pred.len()).collect();
    let mut order: Vec<usize> = (0..n).filter(|&i| indeg[i] == 0).collect();
    let mut at = 0;
    while at < order.len() {
        let o = order[at];
        at += 1;
        for &s in &plan.ops[o].succ {
            indeg[s] -= 1;
            if indeg[s] == 0 {
                order.push(s);
            }
        }
    }
    let mut rank = vec![usize::MAX; n];
    for (i, &o) in order.iter().enumerate() {
        rank[o] = i;
    }
    let hint = |o: usize| plan.ops[o].expected_s.filter(|&d| d > 0.0);
    let hints: Vec<f64> = (0..n).filter_map(hint).collect();
    let typical = if hints.is_empty() {
        1.0
    } else {
        hints.iter().sum::<f64>() / hints.len() as f64
    };
    let length = |o: usize| hint(o).map_or(1.0, |d| d / typical);
    let mut critical = vec![1.0; n];
    for &o in order.iter().rev() {
        let longest = plan.ops[o]
            .succ
            .iter()
            .map(|&s| critical[s])
            .fold(0.0, f64::max);
        critical[o] = length(o) + longest;
    }
    (order, rank, critical)
}

/// The model's chains of operations per position: see [`Memory::writer_before`] and
/// [`Memory::after`]. Operations at one position are totally ordered in a valid model, so
/// a topological order visits each position's chain in order.
#[allow(clippy::type_complexity)]
fn chains(
    plan: &Plan,
    world: &WorldModel,
    order: &[usize],
    places: &[Vec<usize>],
) -> (
    Vec<Vec<(usize, Option<usize>)>>,
    Vec<Vec<(usize, Observation)>>,
) {
    let n = plan.len();
    let mut last: Vec<Option<usize>> = vec![None; world.len()];
    let mut writer_before: Vec<Vec<(usize, Option<usize>)>> = vec![Vec::new(); n];
    // Per operation and place: the next operation with a condition there.
    let mut next: HashMap<(usize, usize), usize> = HashMap::new();
    for &o in order {
        let info = &plan.ops[o];
        for c in info.pre.iter().chain(&info.post) {
            let Some(p) = world.index(c.position()) else {
                continue;
            };
            if writer_before[o].iter().any(|(q, _)| *q == p) {
                continue;
            }
            writer_before[o].push((p, last[p]));
            if let Some(w) = last[p] {
                next.entry((w, p)).or_insert(o);
            }
        }
        for &p in &places[o] {
            last[p] = Some(o);
        }
    }
    let expect = |c: &Condition| match c {
        Condition::ObjectAt { object_type, .. } => Some(Observation::Object {
            object_type: object_type.clone(),
            stamped: false,
        }),
        Condition::Empty { .. } => Some(Observation::Empty),
        _ => None,
    };
    let mut after: Vec<Vec<(usize, Observation)>> = vec![Vec::new(); n];
    for o in 0..n {
        for &p in &places[o] {
            let id = world.id(p);
            let from_post = plan.ops[o]
                .post
                .iter()
                .filter(|c| c.position() == id)
                .find_map(expect);
            let from_next = || {
                let s = *next.get(&(o, p))?;
                plan.ops[s]
                    .pre
                    .iter()
                    .filter(|c| c.position() == id)
                    .find_map(expect)
            };
            if let Some(seen) = from_post.or_else(from_next) {
                after[o].push((p, seen));
            }
        }
    }
    (writer_before, after)
}

impl Coordinator for Memory {
    fn strategy(&self) -> Strategy {
        Strategy::Memory
    }

    fn next(&mut self, feedback: Option<Feedback>) -> Result<Command, EngineError> {
        let Some(fb) = feedback else {
            return match self.state {
                State::Ready => Ok(self.decide()),
                State::Finished => Ok(Command::Finished),
                _ => Err(EngineError::Protocol(
                    "the last command was not answered".into(),
                )),
            };
        };
        self.t = fb.t();
        let state = std::mem::replace(&mut self.state, State::Ready);
        match (state, fb) {
            (State::Sensing { pose }, Feedback::Seen { t, seen }) => {
                self.arm = pose;
                self.observe(seen, t);
            }
            (
                State::Executing { op },
                Feedback::Executed {
                    op: done,
                    outcome,
                    t,
                },
            ) => {
                if done != op {
                    self.state = State::Executing { op };
                    return Err(EngineError::Protocol(format!(
                        "feedback for operation {done} while {op} is executing"
                    )));
                }
                if let Some(&last) = self.places[op].last() {
                    self.arm = self.world.point(last);
                }
                match outcome {
                    Outcome::Done => self.executed(op, t),
                    Outcome::Failed(reason) => self.failed(op, reason, t),
                    // Nothing moved and nothing was learnt but the claim.
                    Outcome::Yielded(_) => self.foreign[op] = true,
                }
            }
            (State::Waiting, Feedback::Woke { .. }) => {}
            (State::Finished, _) => {
                self.state = State::Finished;
                return Ok(Command::Finished);
            }
            (state, fb) => {
                let msg = format!("unexpected feedback {fb:?} in state {state:?}");
                self.state = state;
                return Err(EngineError::Protocol(msg));
            }
        }
        Ok(self.decide())
    }

    fn take_notes(&mut self) -> Vec<Note> {
        let mut notes = self.progress.take_notes();
        notes.append(&mut self.notes);
        notes
    }

    fn is_finished(&self) -> bool {
        matches!(self.state, State::Finished)
    }

    fn share(&mut self, seen: Vec<(String, Observation)>, t: f64) {
        for (id, obs) in seen {
            if let Some(p) = self.world.index(&id) {
                if obs.is_unknown() {
                    self.hand_at[p] = Some(self.hand_at[p].map_or(t, |h| h.max(t)));
                    self.others_seen = true;
                }
                self.world.observe_shared(p, obs, t);
            }
        }
    }

    fn claimed_by_other(&mut self, op: usize, claimed: bool, _t: f64) {
        if let Some(f) = self.foreign.get_mut(op) {
            *f = claimed;
            // A released claim: what the other robot did there is learnt by looking.
            if !claimed {
                for &p in &self.places[op].clone() {
                    self.world.forget(p);
                }
            }
        }
    }
}
