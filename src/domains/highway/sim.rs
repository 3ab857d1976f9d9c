//! The highway simulator: a port of highway-env's `highway-fast-v0` as the ReGuS artifact configures
//! it (`regus-other-domains.md` §2), written from highway-env's documented behaviour and constants.
//!
//! - A straight road of `lanes` lanes along +x, 4 m wide, lane 0 at y = 0 (the leftmost: y grows to
//!   the right of the driving direction, as in highway-env's screen coordinates), 10 km long.
//! - Every vehicle is a kinematic bicycle (`Vehicle::step`), 5 m × 2 m, |v| ≤ 40 m/s.
//! - The ego is highway-env's `MDPVehicle` (target speeds 20/25/30, `act_meta`); the others are
//!   `IDMVehicle`s (IDM longitudinal control, MOBIL lane changes, a randomized exponent δ).
//! - One meta-action is one policy step of 1 s: 5 frames of 0.2 s, each `act` then `step` for every
//!   vehicle in order, then the ego's collisions (rotated rectangles, separating axes, with the
//!   next-step sweep that highway-env uses to displace and crash vehicles one frame early).
//!
//! The order of every update is highway-env's, so that decisions a vehicle takes in a frame see the
//! targets the vehicles before it chose in the same frame. A step allocates nothing.

use nalgebra::Vector2;

pub type V2 = Vector2<f64>;

/// Vehicle length and width [m].
pub const LENGTH: f64 = 5.0;
pub const WIDTH: f64 = 2.0;
/// Lane width [m].
pub const LANE_WIDTH: f64 = 4.0;
/// The road's length [m] (highway-env's `straight_road_network`).
pub const ROAD_LENGTH: f64 = 10_000.0;
/// The lanes' speed limit [m/s].
pub const SPEED_LIMIT: f64 = 30.0;
/// Integration step [s] (simulation frequency 5 Hz).
pub const DT: f64 = 0.2;
/// Frames per meta-action (policy frequency 1 Hz).
pub const FRAMES: usize = 5;
const MAX_SPEED: f64 = 40.0;
const MIN_SPEED: f64 = -40.0;

// ControlledVehicle.
const TAU_ACC: f64 = 0.6;
const TAU_HEADING: f64 = 0.2;
const TAU_LATERAL: f64 = 0.6;
const KP_A: f64 = 1.0 / TAU_ACC;
const KP_HEADING: f64 = 1.0 / TAU_HEADING;
const KP_LATERAL: f64 = 1.0 / TAU_LATERAL;
const MAX_STEERING_ANGLE: f64 = std::f64::consts::PI / 3.0;

/// MDPVehicle's target speeds.
pub const TARGET_SPEEDS: [f64; 3] = [20.0, 25.0, 30.0];

// IDMVehicle.
const ACC_MAX: f64 = 6.0;
const COMFORT_ACC_MAX: f64 = 3.0;
const COMFORT_ACC_MIN: f64 = -5.0;
const DISTANCE_WANTED: f64 = 5.0 + LENGTH;
const TIME_WANTED: f64 = 1.5;
/// The IDM exponent's default, and the range `randomize_behavior` draws it from.
pub const DELTA: f64 = 4.0;
pub const DELTA_RANGE: [f64; 2] = [3.5, 4.5];
const LANE_CHANGE_MIN_ACC_GAIN: f64 = 0.2;
const LANE_CHANGE_MAX_BRAKING_IMPOSED: f64 = 2.0;
const LANE_CHANGE_DELAY: f64 = 1.0;

/// A meta-action of highway-env's `DiscreteMetaAction` (its indexes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Meta {
    LaneLeft = 0,
    Idle = 1,
    LaneRight = 2,
    Faster = 3,
    Slower = 4,
}

/// What drives a vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Driver {
    /// The controlled vehicle (`MDPVehicle`): the index of its target speed.
    Ego { speed_index: usize },
    /// An `IDMVehicle`: its IDM exponent δ and its lane-change timer [s].
    Idm { delta: f64, timer: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vehicle {
    pub position: V2,
    pub heading: f64,
    pub speed: f64,
    /// The closest lane (highway-env's `lane_index[2]`).
    pub lane: usize,
    pub target_lane: usize,
    pub target_speed: f64,
    /// The stored low-level action.
    pub steering: f64,
    pub acceleration: f64,
    pub crashed: bool,
    /// (cos, sin) of the heading, kept with it.
    dir: V2,
    /// A displacement to apply at the next step (a predicted collision), which also crashes it.
    pub impact: Option<V2>,
    pub driver: Driver,
}

impl Vehicle {
    fn new(road: &Road, position: V2, heading: f64, speed: f64, driver: Driver) -> Vehicle {
        let lane = road.closest_lane(position);
        let mut v = Vehicle {
            position,
            heading,
            speed,
            lane,
            target_lane: lane,
            target_speed: speed,
            steering: 0.0,
            acceleration: 0.0,
            crashed: false,
            dir: V2::new(heading.cos(), heading.sin()),
            impact: None,
            driver,
        };
        if let Driver::Ego { .. } = driver {
            // MDPVehicle.__init__: the target speed snaps to the nearest allowed one.
            let i = speed_to_index(v.target_speed);
            v.driver = Driver::Ego { speed_index: i };
            v.target_speed = TARGET_SPEEDS[i];
        }
        v
    }

    /// The ego at `position` with `speed` (an `MDPVehicle`).
    pub fn ego(road: &Road, position: V2, speed: f64) -> Vehicle {
        Vehicle::new(road, position, 0.0, speed, Driver::Ego { speed_index: 1 })
    }

    /// An IDM vehicle with exponent `delta`; its lane-change timer starts as highway-env's does,
    /// from its position.
    pub fn idm(road: &Road, position: V2, speed: f64, delta: f64) -> Vehicle {
        let timer = ((position.x + position.y) * std::f64::consts::PI) % LANE_CHANGE_DELAY;
        Vehicle::new(road, position, 0.0, speed, Driver::Idm { delta, timer })
    }

    pub fn is_ego(&self) -> bool {
        matches!(self.driver, Driver::Ego { .. })
    }

    pub fn direction(&self) -> V2 {
        self.dir
    }

    pub fn velocity(&self) -> V2 {
        self.speed * self.direction()
    }

    /// The ego's speed index (for an IDM vehicle, the nearest one to its speed).
    pub fn speed_index(&self) -> usize {
        match self.driver {
            Driver::Ego { speed_index } => speed_index,
            Driver::Idm { .. } => speed_to_index(self.speed),
        }
    }

    /// The corners of the vehicle's rectangle, in highway-env's order.
    pub fn polygon(&self) -> [V2; 4] {
        let (c, s) = (self.dir.x, self.dir.y);
        let corner = |lx: f64, ly: f64| self.position + V2::new(c * lx - s * ly, s * lx + c * ly);
        let (l, w) = (LENGTH / 2.0, WIDTH / 2.0);
        [corner(-l, -w), corner(-l, w), corner(l, w), corner(l, -w)]
    }

    /// `Vehicle.step`: the kinematic bicycle over `dt`, with a crashed vehicle braking to a stop.
    fn step(&mut self, road: &Road, dt: f64) {
        if let Driver::Idm { timer, .. } = &mut self.driver {
            *timer += dt;
        }
        // clip_actions
        if self.crashed {
            self.steering = 0.0;
            self.acceleration = -self.speed;
        }
        if self.speed > MAX_SPEED {
            self.acceleration = self.acceleration.min(MAX_SPEED - self.speed);
        } else if self.speed < MIN_SPEED {
            self.acceleration = self.acceleration.max(MIN_SPEED - self.speed);
        }
        let beta = (0.5 * self.steering.tan()).atan();
        let h = self.heading + beta;
        self.position += self.speed * V2::new(h.cos(), h.sin()) * dt;
        if let Some(impact) = self.impact.take() {
            self.position += impact;
            self.crashed = true;
        }
        self.heading += self.speed * beta.sin() / (LENGTH / 2.0) * dt;
        self.dir = V2::new(self.heading.cos(), self.heading.sin());
        self.speed += self.acceleration * dt;
        self.lane = road.closest_lane(self.position);
    }
}

/// `MDPVehicle.speed_to_index`: the nearest target speed's index (numpy's round half to even).
pub fn speed_to_index(speed: f64) -> usize {
    let x = (speed - TARGET_SPEEDS[0]) / (TARGET_SPEEDS[2] - TARGET_SPEEDS[0]);
    let i = (x * 2.0).round_ties_even().clamp(0.0, 2.0);
    i as usize
}

fn not_zero(x: f64) -> f64 {
    const EPS: f64 = 1e-2;
    if x.abs() > EPS {
        x
    } else if x >= 0.0 {
        EPS
    } else {
        -EPS
    }
}

fn wrap_to_pi(x: f64) -> f64 {
    use std::f64::consts::PI;
    (x + PI).rem_euclid(2.0 * PI) - PI
}

/// The straight road: its lanes, the geometry every lane shares.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Road {
    pub lanes: usize,
}

impl Road {
    /// The y of lane `i`'s centre line.
    pub fn lane_y(&self, i: usize) -> f64 {
        i as f64 * LANE_WIDTH
    }

    /// `get_closest_lane_index`: every lane of the one road has the same heading and extent, so the
    /// closest is the nearest centre line (the first on a tie).
    pub fn closest_lane(&self, p: V2) -> usize {
        let mut best = 0;
        let mut best_d = f64::INFINITY;
        for i in 0..self.lanes {
            let d = (p.y - self.lane_y(i)).abs();
            if d < best_d {
                best_d = d;
                best = i;
            }
        }
        best
    }

    /// `is_reachable_from`: within two lane widths laterally, on the road's extent.
    fn reachable(&self, lane: usize, p: V2) -> bool {
        (p.y - self.lane_y(lane)).abs() <= 2.0 * LANE_WIDTH
            && 0.0 <= p.x
            && p.x < ROAD_LENGTH + LENGTH
    }

    /// `on_lane` with a margin of 1 m.
    fn on_lane(&self, lane: usize, p: V2) -> bool {
        (p.y - self.lane_y(lane)).abs() <= LANE_WIDTH / 2.0 + 1.0
            && -LENGTH <= p.x
            && p.x < ROAD_LENGTH + LENGTH
    }
}

/// The whole scene. `vehicles[0]` is the ego.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub road: Road,
    pub vehicles: Vec<Vehicle>,
    /// Per lane, the vehicles `on_lane` (margin 1 m) as `(x, index)`, sorted: rebuilt at the
    /// start of every frame, when positions are fixed until the vehicles step.
    on_lane: Vec<Vec<(f64, usize)>>,
}

impl Scene {
    pub fn new(road: Road, vehicles: Vec<Vehicle>) -> Scene {
        let mut s = Scene {
            road,
            vehicles,
            on_lane: Vec::new(),
        };
        // Room for every vehicle in every lane: rebuilding the index never allocates.
        let n = s.vehicles.len();
        s.on_lane = (0..road.lanes).map(|_| Vec::with_capacity(n)).collect();
        s.index_lanes();
        s
    }

    /// Rebuild [`Scene::on_lane`] (no allocation once the lists have grown).
    fn index_lanes(&mut self) {
        self.on_lane.resize_with(self.road.lanes, Vec::new);
        for l in &mut self.on_lane {
            l.clear();
        }
        for (j, v) in self.vehicles.iter().enumerate() {
            let p = v.position;
            // A vehicle is within 3 m of at most two centre lines, 4 m apart.
            let lo = ((p.y - 3.0) / LANE_WIDTH).ceil().max(0.0) as usize;
            let hi = ((p.y + 3.0) / LANE_WIDTH).floor();
            if hi < 0.0 {
                continue;
            }
            for lane in lo..=(hi as usize).min(self.road.lanes.saturating_sub(1)) {
                if self.road.on_lane(lane, p) {
                    self.on_lane[lane].push((p.x, j));
                }
            }
        }
        for l in &mut self.on_lane {
            l.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        }
    }
    pub fn ego(&self) -> &Vehicle {
        &self.vehicles[0]
    }

    /// `Road.neighbour_vehicles`: the vehicles just ahead of and just behind vehicle `i`'s
    /// position, among those on `lane`.
    fn neighbours(&self, i: usize, lane: usize) -> (Option<usize>, Option<usize>) {
        let s = self.vehicles[i].position.x;
        let Some(list) = self.on_lane.get(lane) else {
            return (None, None);
        };
        let k = list.partition_point(|&(x, _)| x < s);
        // Ahead: the nearest position at or past s, the last vehicle there in list order (the
        // scan in highway-env keeps the last of equals).
        let mut front = None;
        let mut x0 = f64::NAN;
        for &(x, j) in &list[k..] {
            if j == i {
                continue;
            }
            if front.is_some() && x != x0 {
                break;
            }
            x0 = x;
            front = Some(j);
        }
        // Behind: the nearest position before s, the first vehicle there (it keeps the first).
        let rear = list[..k].last().map(|&(x1, _)| {
            let first = list[..k].partition_point(|&(x, _)| x < x1);
            list[first].1
        });
        (front, rear)
    }

    /// `IDMVehicle.acceleration` as vehicle `me` (whose δ applies) computes it for `ego` behind
    /// `front`.
    fn idm_acceleration(&self, me: usize, ego: Option<usize>, front: Option<usize>) -> f64 {
        let Some(e) = ego else { return 0.0 };
        self.free_road(me, e) - self.interaction(e, front)
    }

    /// The IDM's free-road term for `e` with `me`'s exponent.
    fn free_road(&self, me: usize, e: usize) -> f64 {
        let delta = match self.vehicles[me].driver {
            Driver::Idm { delta, .. } => delta,
            Driver::Ego { .. } => DELTA,
        };
        let ev = &self.vehicles[e];
        let target = ev.target_speed.clamp(0.0, SPEED_LIMIT);
        COMFORT_ACC_MAX * (1.0 - (ev.speed.max(0.0) / not_zero(target).abs()).powf(delta))
    }

    /// The IDM's interaction term of `e` behind `front` (0 without one).
    fn interaction(&self, e: usize, front: Option<usize>) -> f64 {
        let Some(f) = front else { return 0.0 };
        let (ev, fv) = (&self.vehicles[e], &self.vehicles[f]);
        let d = fv.position.x - ev.position.x;
        COMFORT_ACC_MAX * (desired_gap(ev, fv) / not_zero(d)).powi(2)
    }

    /// `IDMVehicle.change_lane_policy` for vehicle `i` (MOBIL, at most once per second).
    fn change_lane_policy(&mut self, i: usize) {
        let me = self.vehicles[i];
        if me.lane != me.target_lane {
            // Abort if another vehicle is already changing into the same lane just ahead.
            for (j, v) in self.vehicles.iter().enumerate() {
                if j != i && v.lane != me.target_lane && v.target_lane == me.target_lane {
                    let d = v.position.x - me.position.x;
                    if 0.0 < d && d < desired_gap(&me, v) {
                        self.vehicles[i].target_lane = me.lane;
                        break;
                    }
                }
            }
            return;
        }
        let Driver::Idm { timer, delta } = me.driver else {
            return;
        };
        if LANE_CHANGE_DELAY >= timer {
            return;
        }
        self.vehicles[i].driver = Driver::Idm { delta, timer: 0.0 };
        let sides = [me.lane.checked_sub(1), Some(me.lane + 1)];
        for lane in sides.into_iter().flatten() {
            if lane >= self.road.lanes || !self.road.reachable(lane, me.position) {
                continue;
            }
            if me.speed.abs() < 1.0 {
                continue;
            }
            if self.mobil(i, lane) {
                self.vehicles[i].target_lane = lane;
            }
        }
    }

    /// `IDMVehicle.mobil` with politeness 0 and no route.
    fn mobil(&self, i: usize, lane: usize) -> bool {
        let (new_preceding, new_following) = self.neighbours(i, lane);
        let new_following_pred_a = self.idm_acceleration(i, new_following, Some(i));
        if new_following_pred_a < -LANE_CHANGE_MAX_BRAKING_IMPOSED {
            return false;
        }
        let (old_preceding, _) = self.neighbours(i, self.vehicles[i].lane);
        let free = self.free_road(i, i);
        let self_pred_a = free - self.interaction(i, new_preceding);
        let self_a = free - self.interaction(i, old_preceding);
        // POLITENESS is 0: the followers' terms drop out.
        self_pred_a - self_a >= LANE_CHANGE_MIN_ACC_GAIN
    }

    /// `ControlledVehicle.steering_control` toward vehicle `i`'s target lane.
    fn steering_control(&self, i: usize) -> f64 {
        let v = &self.vehicles[i];
        let lateral = v.position.y - self.road.lane_y(v.target_lane);
        // A straight lane heads along +x everywhere, also at the pursuit look-ahead (0.1 s).
        let lane_future_heading = 0.0;
        let lateral_speed_command = -KP_LATERAL * lateral;
        let heading_command = (lateral_speed_command / not_zero(v.speed))
            .clamp(-1.0, 1.0)
            .asin();
        let heading_ref = lane_future_heading
            + heading_command.clamp(-std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4);
        let heading_rate_command = KP_HEADING * wrap_to_pi(heading_ref - v.heading);
        let slip_angle = (LENGTH / 2.0 / not_zero(v.speed) * heading_rate_command)
            .clamp(-1.0, 1.0)
            .asin();
        let steering = (2.0 * slip_angle.tan()).atan();
        steering.clamp(-MAX_STEERING_ANGLE, MAX_STEERING_ANGLE)
    }

    /// `ControlledVehicle.act` without a meta-action: steer to the target lane, track the target
    /// speed. (`follow_road` never fires within a 10 km road's first 9997 m.)
    fn controlled_act(&mut self, i: usize) {
        let steering = self.steering_control(i);
        let v = &mut self.vehicles[i];
        v.steering = steering.clamp(-MAX_STEERING_ANGLE, MAX_STEERING_ANGLE);
        v.acceleration = KP_A * (v.target_speed - v.speed);
    }

    /// `MDPVehicle.act(meta)`: the ego's decision at the start of a policy step.
    pub fn act_meta(&mut self, meta: Meta) {
        let road = self.road;
        let v = &mut self.vehicles[0];
        match meta {
            Meta::Faster | Meta::Slower => {
                let now = speed_to_index(v.speed) as i64;
                let i = if meta == Meta::Faster {
                    now + 1
                } else {
                    now - 1
                };
                let i = i.clamp(0, TARGET_SPEEDS.len() as i64 - 1) as usize;
                v.driver = Driver::Ego { speed_index: i };
                v.target_speed = TARGET_SPEEDS[i];
            }
            Meta::LaneRight | Meta::LaneLeft => {
                let to = if meta == Meta::LaneRight {
                    (v.target_lane + 1).min(road.lanes.saturating_sub(1))
                } else {
                    v.target_lane.saturating_sub(1)
                };
                if road.reachable(to, v.position) {
                    v.target_lane = to;
                }
            }
            Meta::Idle => {}
        }
        self.controlled_act(0);
    }

    /// `IDMVehicle.act`.
    fn idm_act(&mut self, i: usize) {
        if self.vehicles[i].crashed {
            return;
        }
        self.change_lane_policy(i);
        let steering = self.steering_control(i);
        let v = self.vehicles[i];
        let (front, _) = self.neighbours(i, v.lane);
        let free = self.free_road(i, i);
        let mut a = free - self.interaction(i, front);
        if v.lane != v.target_lane {
            let (front, _) = self.neighbours(i, v.target_lane);
            a = a.min(free - self.interaction(i, front));
        }
        let v = &mut self.vehicles[i];
        v.steering = steering.clamp(-MAX_STEERING_ANGLE, MAX_STEERING_ANGLE);
        v.acceleration = a.clamp(-ACC_MAX, ACC_MAX);
    }

    /// One frame: every vehicle acts, then steps, then the ego's collisions.
    pub fn frame(&mut self) {
        self.index_lanes();
        for i in 0..self.vehicles.len() {
            if self.vehicles[i].is_ego() {
                self.controlled_act(i);
            } else {
                self.idm_act(i);
            }
        }
        let road = self.road;
        for v in &mut self.vehicles {
            v.step(&road, DT);
        }
        // Only the controlled vehicle checks collisions in highway-fast, so only its pairs count.
        for j in 1..self.vehicles.len() {
            self.handle_collision(0, j);
        }
    }

    /// `RoadObject.handle_collisions(a, b)`.
    fn handle_collision(&mut self, a: usize, b: usize) {
        let (va, vb) = (&self.vehicles[a], &self.vehicles[b]);
        let diagonal = (LENGTH * LENGTH + WIDTH * WIDTH).sqrt();
        if (vb.position - va.position).norm() > diagonal + va.speed * DT {
            return;
        }
        let (intersecting, will, translation) = polygons_intersecting(
            &va.polygon(),
            &vb.polygon(),
            va.velocity() * DT,
            vb.velocity() * DT,
        );
        if will {
            self.vehicles[a].impact = Some(translation / 2.0);
            self.vehicles[b].impact = Some(-translation / 2.0);
        }
        if intersecting {
            self.vehicles[a].crashed = true;
            self.vehicles[b].crashed = true;
        }
    }

    /// One policy step (1 s): the ego's meta-action, then five frames.
    pub fn step(&mut self, meta: Meta) {
        self.act_meta(meta);
        for _ in 0..FRAMES {
            self.frame();
        }
    }

    /// Whether the TTC grid (`compute_ttc_grid`, observed as `TimeToCollisionObservation`) has no
    /// predicted collision in lane column `column` (0 left, 1 current, 2 right) within the first
    /// `bins` one-second bins, in the observation row the artifact reads from the ego's absolute
    /// speed (`TTC_view`). Lanes beyond the road are padded with collisions.
    pub fn clear(&self, column: usize, bins: usize) -> bool {
        let ego = self.ego();
        let lane = ego.lane as i64 + column as i64 - 1;
        if lane < 0 || lane >= self.road.lanes as i64 {
            return bins == 0;
        }
        // The observation's rows are the grid's speed rows around the ego's speed index, clamped.
        let row = if ego.speed > TARGET_SPEEDS[1] {
            2
        } else if ego.speed > TARGET_SPEEDS[0] {
            1
        } else {
            0
        };
        let grid_row = (ego.speed_index() as i64 - 1 + row).clamp(0, 2) as usize;
        !self.ttc_hits(grid_row, lane as usize, bins)
    }

    /// Whether some vehicle in `lane` has a cost in bins `0..bins` of speed row `row`.
    fn ttc_hits(&self, row: usize, lane: usize, bins: usize) -> bool {
        let ego = self.ego();
        let ego_speed = TARGET_SPEEDS[row];
        let margin = LENGTH / 2.0 + LENGTH / 2.0;
        let dir = ego.direction();
        for other in &self.vehicles[1..] {
            if other.lane != lane || ego_speed == other.speed {
                continue;
            }
            let projected = other.speed * other.direction().dot(&dir);
            for m in [0.0, -margin, margin] {
                let distance = other.position.x - ego.position.x + m;
                let ttc = distance / not_zero(ego_speed - projected);
                if ttc < 0.0 {
                    continue;
                }
                // The cost goes into both the lower and the upper bin.
                if (ttc.trunc() as usize) < bins || (ttc.ceil() as usize) < bins {
                    return true;
                }
            }
        }
        false
    }
}

/// `RoadObject.polygon`'s test (highway-env's `utils.are_polygons_intersecting`): whether the
/// rectangles intersect now, whether they will once `a` and `b` move by their displacements, and the
/// smallest translation that separates them.
pub fn polygons_intersecting(a: &[V2; 4], b: &[V2; 4], da: V2, db: V2) -> (bool, bool, V2) {
    let mut intersecting = true;
    let mut will = true;
    let mut min_distance = f64::INFINITY;
    let mut axis = V2::zeros();
    let centre = |p: &[V2; 4]| (p[0] + p[1] + p[2] + p[3]) / 4.0;
    let d = centre(a) - centre(b);
    for polygon in [a, b] {
        for k in 0..4 {
            let (p1, p2) = (polygon[k], polygon[(k + 1) % 4]);
            let normal = V2::new(p1.y - p2.y, p2.x - p1.x).normalize();
            let (mut min_a, mut max_a) = project(a, normal);
            let (min_b, max_b) = project(b, normal);
            if interval_distance(min_a, max_a, min_b, max_b) > 0.0 {
                intersecting = false;
            }
            let v = normal.dot(&(da - db));
            if v < 0.0 {
                min_a += v;
            } else {
                max_a += v;
            }
            let distance = interval_distance(min_a, max_a, min_b, max_b);
            if distance > 0.0 {
                will = false;
            }
            if !intersecting && !will {
                break;
            }
            if distance.abs() < min_distance {
                min_distance = distance.abs();
                axis = if d.dot(&normal) > 0.0 {
                    normal
                } else {
                    -normal
                };
            }
        }
    }
    let translation = if will {
        min_distance * axis
    } else {
        V2::zeros()
    };
    (intersecting, will, translation)
}

fn project(p: &[V2; 4], axis: V2) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for q in p {
        let x = q.dot(&axis);
        lo = lo.min(x);
        hi = hi.max(x);
    }
    (lo, hi)
}

fn interval_distance(min_a: f64, max_a: f64, min_b: f64, max_b: f64) -> f64 {
    if min_a < min_b {
        min_b - max_a
    } else {
        min_a - max_b
    }
}

fn desired_gap(ego: &Vehicle, front: &Vehicle) -> f64 {
    let ab = -COMFORT_ACC_MAX * COMFORT_ACC_MIN;
    let dv = (ego.velocity() - front.velocity()).dot(&ego.direction());
    DISTANCE_WANTED + ego.speed * TIME_WANTED + ego.speed * dv / (2.0 * ab.sqrt())
}
