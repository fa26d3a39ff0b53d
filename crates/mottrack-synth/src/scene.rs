//! The three scripted scenes of the synthetic benchmark: the static occluders (pillars,
//! parked vehicles, a sign post), and every actor's path on the ground (foot point per
//! frame, linear between waypoints, so velocities are constant as the Kalman filter
//! assumes). Boxes follow a simple ground-plane perspective: a person whose feet are at
//! image row `y` is `(y - horizon) * height_slope` pixels tall and 0.41 times as wide.
//! The geometry is fixed; the seed only drives the detector noise and the features.

use mottrack_core::geometry::Tlwh;

/// Width over height of a standing person's box (MOT pedestrians are about 0.41).
const PERSON_ASPECT: f64 = 0.41;

/// What an actor is, which decides its gt class and conf flag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Class 1, conf 1: a pedestrian that is evaluated.
    Pedestrian,
    /// Class 1, conf 0: a pedestrian the evaluation ignores (zero-marked row).
    IgnoredPedestrian,
    /// Class 7, conf 0: a standing or sitting person (a distractor).
    StaticPerson,
    /// Class 2, conf 0: a cyclist (a distractor).
    PersonOnVehicle,
    /// Class 12, conf 0: a person's reflection in a shop window (a distractor; it hides
    /// nobody).
    Reflection,
}

impl Kind {
    /// The MOT17 class id.
    pub fn class(self) -> u32 {
        match self {
            Kind::Pedestrian | Kind::IgnoredPedestrian => 1,
            Kind::PersonOnVehicle => 2,
            Kind::StaticPerson => 7,
            Kind::Reflection => 12,
        }
    }

    /// The gt conf flag: 1 if the row is evaluated.
    pub fn considered(self) -> bool {
        self == Kind::Pedestrian
    }

    /// Whether the actor hides what is behind it.
    pub fn occludes(self) -> bool {
        self != Kind::Reflection
    }
}

/// Whose appearance an actor has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Look {
    /// Its own random appearance.
    Own,
    /// Similar to the actor with this id (a look-alike, or a reflection of it).
    Like(u32),
}

/// A point of an actor's path: where its feet are in a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// The frame (1-based).
    pub frame: u32,
    /// Foot point column.
    pub x: f64,
    /// Foot point row (larger is nearer the camera).
    pub y: f64,
}

/// A person (or person-like distractor) of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Actor {
    pub id: u32,
    pub kind: Kind,
    pub look: Look,
    /// Size relative to the perspective height (children < 1).
    pub scale: f64,
    /// Waypoints in frame order; the actor exists from the first to the last.
    pub path: Vec<Waypoint>,
    /// What the actor is there to exercise.
    pub role: &'static str,
}

/// A static rectangle that hides people whose feet are above (farther than) its bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Occluder {
    pub id: u32,
    /// The MOT17 class id (3 car, 9 occluder).
    pub class: u32,
    /// Where it is.
    pub rect: Tlwh,
    pub name: &'static str,
}

/// One synthetic sequence's script.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: &'static str,
    /// One line on what the scene is about.
    pub summary: &'static str,
    /// Number of frames (frames are 1..=frames).
    pub frames: u32,
    pub frame_rate: u32,
    pub width: u32,
    pub height: u32,
    /// The image row of the horizon (people there have zero height).
    pub horizon: f64,
    /// Pixels of person height per pixel of foot row below the horizon.
    pub height_slope: f64,
    /// Static occluders.
    pub occluders: Vec<Occluder>,
    /// People and distractors.
    pub actors: Vec<Actor>,
}

impl Actor {
    /// The foot point in `frame`, if the actor exists then.
    pub fn foot(&self, frame: u32) -> Option<(f64, f64)> {
        let first = self.path.first()?;
        let last = self.path.last()?;
        if frame < first.frame || frame > last.frame {
            return None;
        }
        for pair in self.path.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            if frame >= a.frame && frame <= b.frame {
                if b.frame == a.frame {
                    return Some((a.x, a.y));
                }
                let t = f64::from(frame - a.frame) / f64::from(b.frame - a.frame);
                return Some((a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t));
            }
        }
        Some((first.x, first.y))
    }
}

impl Scene {
    /// The full (amodal) box of `actor` in `frame`.
    pub fn actor_box(&self, actor: &Actor, frame: u32) -> Option<Tlwh> {
        let (x, y) = actor.foot(frame)?;
        let h = (y - self.horizon) * self.height_slope * actor.scale;
        let w = h * PERSON_ASPECT;
        Some(Tlwh { x: x - w / 2.0, y: y - h, w, h })
    }

    /// The perspective height of a person standing at foot row `y`.
    pub fn person_height(&self, y: f64) -> f64 {
        (y - self.horizon) * self.height_slope
    }
}

/// A pedestrian walking at constant velocity from `from` to `to` (frame, foot x, foot y).
fn walk(id: u32, kind: Kind, from: (u32, f64, f64), to: (u32, f64, f64), role: &'static str) -> Actor {
    let path = vec![Waypoint { frame: from.0, x: from.1, y: from.2 }, Waypoint { frame: to.0, x: to.1, y: to.2 }];
    Actor { id, kind, look: Look::Own, scale: 1.0, path, role }
}

fn looking_like(mut actor: Actor, other: u32) -> Actor {
    actor.look = Look::Like(other);
    actor
}

fn scaled(mut actor: Actor, scale: f64) -> Actor {
    actor.scale = scale;
    actor
}

fn occluder(id: u32, class: u32, x: f64, y: f64, w: f64, h: f64, name: &'static str) -> Occluder {
    Occluder { id, class, rect: Tlwh { x, y, w, h }, name }
}

/// Class id of a parked vehicle.
const CAR: u32 = 3;
/// Class id of an occluder (pillar, post).
const OCCLUDER: u32 = 9;

/// The three scenes, in sequence order (one actor per line: id, kind, start (frame, foot x,
/// foot y), end, role).
#[rustfmt::skip]
pub fn scenes() -> Vec<Scene> {
    use Kind::*;
    let plaza = Scene {
        name: "SYNTH-01",
        summary: "a plaza with two pillars and a parked van: gaps shorter than 30, between 30 and 60 and \
                  longer than 60 frames, a look-alike crossing, partly visible and small people",
        frames: 300, frame_rate: 30, width: 1920, height: 1080, horizon: 430.0, height_slope: 0.62,
        occluders: vec![
            occluder(101, OCCLUDER, 560.0, 60.0, 150.0, 820.0, "pillar A"),
            occluder(102, OCCLUDER, 1230.0, 60.0, 55.0, 790.0, "pillar B (narrow)"),
            occluder(103, CAR, 1420.0, 600.0, 430.0, 240.0, "parked van"),
        ],
        actors: vec![
            walk(1, Pedestrian, (1, 150.0, 760.0), (300, 987.0, 760.0), "walks right behind pillar A (30-60 frame gap)"),
            walk(2, Pedestrian, (1, 1700.0, 700.0), (300, 1102.0, 700.0), "walks left, legs hidden by the van, then past narrow pillar B"),
            walk(3, Pedestrian, (1, 1980.0, 810.0), (300, 1089.0, 810.0), "enters right and walks behind the van (gap over 60 frames)"),
            walk(4, Pedestrian, (60, 1200.0, 860.0), (300, 0.0, 860.0), "fast walker left, crosses 5, behind pillar A (under 30), then the standing person"),
            walk(5, Pedestrian, (80, 640.0, 900.0), (300, 1212.0, 900.0), "near walker right, crosses its look-alike 6"),
            looking_like(walk(6, Pedestrian, (60, 1250.0, 740.0), (300, 420.0, 740.0), "look-alike of 5, crosses it, then behind pillar A (30-60)"), 5),
            walk(7, StaticPerson, (1, 320.0, 930.0), (300, 320.0, 930.0), "a person standing still (class 7)"),
            looking_like(scaled(walk(8, Reflection, (1, 980.0, 560.0), (160, 1203.0, 560.0), "reflection of 1 in a shop window (class 12)"), 0.9), 1),
            walk(9, Pedestrian, (1, 1800.0, 545.0), (300, 1160.0, 545.0), "small far walker left behind narrow pillar B"),
            walk(10, Pedestrian, (180, -70.0, 980.0), (300, 410.0, 980.0), "enters left near the camera, truncated by the border, passes the standing person"),
            walk(11, Pedestrian, (1, 250.0, 660.0), (300, 1070.0, 660.0), "walks right behind pillar A (30-60), crosses 2"),
        ],
    };
    let street = Scene {
        name: "SYNTH-02",
        summary: "a street with a parked truck, a parked car and a sign post: people walking in each \
                  other's shadow, a long gap behind the truck, a cyclist, small look-alikes crossing",
        frames: 300, frame_rate: 30, width: 1920, height: 1080, horizon: 430.0, height_slope: 0.62,
        occluders: vec![
            occluder(101, CAR, 200.0, 420.0, 520.0, 520.0, "parked truck"),
            occluder(102, CAR, 1250.0, 760.0, 420.0, 170.0, "parked car"),
            occluder(103, OCCLUDER, 960.0, 200.0, 70.0, 690.0, "sign post"),
        ],
        actors: vec![
            walk(1, Pedestrian, (1, 2000.0, 990.0), (300, 800.0, 990.0), "near fast walker left, overtakes 2"),
            walk(2, Pedestrian, (1, 1800.0, 950.0), (300, 1202.0, 950.0), "slow walker left, hidden by 1 as it overtakes (30-60)"),
            walk(3, Pedestrian, (1, -60.0, 870.0), (300, 1100.0, 870.0), "walks right behind the truck (gap over 60), past the post"),
            walk(4, Pedestrian, (20, 1500.0, 780.0), (300, 750.0, 780.0), "walks left behind the sign post (under 30), crosses 5"),
            walk(5, Pedestrian, (1, 1000.0, 720.0), (300, 1897.0, 720.0), "walks right, hidden by 4 as they cross (under 30)"),
            walk(6, Pedestrian, (1, 1300.0, 640.0), (300, 911.0, 640.0), "slow walker left, overtaken by 4, behind the sign post (30-60)"),
            walk(7, PersonOnVehicle, (120, -100.0, 900.0), (300, 1520.0, 900.0), "a cyclist (class 2), behind the truck"),
            scaled(walk(8, StaticPerson, (1, 1800.0, 760.0), (300, 1800.0, 760.0), "a person sitting on a bench (class 7)"), 0.7),
            walk(9, Pedestrian, (1, 750.0, 560.0), (300, 1700.0, 560.0), "small far walker right past the post, crosses its look-alike 10"),
            looking_like(walk(10, Pedestrian, (1, 1800.0, 575.0), (300, 760.0, 575.0), "small far look-alike of 9, walking left"), 9),
        ],
    };
    let crowd = Scene {
        name: "SYNTH-03",
        summary: "a small crowd of seven walking left past a pillar, crossed by a group of three; \
                  look-alikes inside the crowd, a slow small walker behind the pillar",
        frames: 270, frame_rate: 25, width: 1280, height: 720, horizon: 280.0, height_slope: 0.62,
        occluders: vec![occluder(101, OCCLUDER, 600.0, 40.0, 80.0, 560.0, "pillar")],
        actors: vec![
            walk(1, Pedestrian, (1, 1330.0, 470.0), (270, 632.8, 470.0), "crowd"),
            walk(2, Pedestrian, (1, 1400.0, 500.0), (270, 700.1, 500.0), "crowd"),
            walk(3, Pedestrian, (10, 1360.0, 530.0), (270, 669.7, 530.0), "crowd"),
            looking_like(walk(4, Pedestrian, (10, 1430.0, 545.0), (270, 739.7, 545.0), "crowd, look-alike of 3 beside it"), 3),
            walk(5, Pedestrian, (25, 1390.0, 485.0), (270, 708.5, 485.0), "crowd"),
            walk(6, Pedestrian, (30, 1330.0, 515.0), (270, 592.2, 515.0), "crowd"),
            scaled(walk(7, Pedestrian, (40, 1380.0, 560.0), (270, 725.4, 560.0), "crowd, a child"), 0.65),
            walk(8, Pedestrian, (90, -40.0, 610.0), (270, 392.0, 610.0), "group of three walking right through the crowd"),
            looking_like(walk(9, Pedestrian, (95, -60.0, 640.0), (270, 360.0, 640.0), "group of three, look-alike of 5"), 5),
            walk(10, Pedestrian, (100, -30.0, 590.0), (270, 395.0, 590.0), "group of three"),
            walk(11, Pedestrian, (1, 380.0, 420.0), (270, 783.5, 420.0), "slow small far walker right behind the pillar (30-60)"),
            walk(12, StaticPerson, (1, 1150.0, 650.0), (270, 1150.0, 650.0), "a person standing still (class 7)"),
            looking_like(scaled(walk(13, Reflection, (1, 1250.0, 400.0), (150, 975.0, 400.0), "reflection of 2 in a window (class 12)"), 0.9), 2),
            walk(14, IgnoredPedestrian, (1, 100.0, 330.0), (270, 369.9, 330.0), "a tiny far pedestrian marked conf 0"),
        ],
    };
    vec![plaza, street, crowd]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_interpolate_linearly() {
        let actor = walk(1, Kind::Pedestrian, (11, 100.0, 500.0), (21, 200.0, 600.0), "");
        assert_eq!(actor.foot(10), None);
        assert_eq!(actor.foot(11), Some((100.0, 500.0)));
        assert_eq!(actor.foot(16), Some((150.0, 550.0)));
        assert_eq!(actor.foot(22), None);
    }

    #[test]
    fn boxes_follow_the_perspective() {
        let scene = &scenes()[0];
        let actor = &scene.actors[0];
        let b = scene.actor_box(actor, 1).unwrap();
        assert_eq!(b.h, (760.0 - 430.0) * 0.62);
        assert_eq!(b.bottom(), 760.0);
        assert_eq!(b.x + b.w / 2.0, 150.0);
    }

    #[test]
    fn ids_are_unique_and_look_alikes_exist() {
        for scene in scenes() {
            let mut ids: Vec<u32> =
                scene.actors.iter().map(|a| a.id).chain(scene.occluders.iter().map(|o| o.id)).collect();
            let count = ids.len();
            ids.sort();
            ids.dedup();
            assert_eq!(ids.len(), count, "{}", scene.name);
            for actor in &scene.actors {
                if let Look::Like(other) = actor.look {
                    assert!(scene.actors.iter().any(|a| a.id == other && a.look == Look::Own), "{}", scene.name);
                }
                assert!(actor.path.windows(2).all(|w| w[0].frame < w[1].frame));
                assert!(actor.path.last().unwrap().frame <= scene.frames);
            }
        }
    }
}
