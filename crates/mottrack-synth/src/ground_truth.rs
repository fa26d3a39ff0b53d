//! The ground truth of a scene: every actor's full box in every frame it exists, with its
//! visibility (the part inside the image and not hidden by nearer occluders or nearer
//! people), and the static occluders as their own gt rows.

use super::scene::{Kind, Scene};
use super::visibility::{Visibility, visibility};
use mottrack_core::geometry::Tlwh;

/// One gt row (`frame,id,x,y,w,h,conf,class,visibility`), plus what the detector needs.
#[derive(Debug, Clone, PartialEq)]
pub struct GtRow {
    /// The frame (1-based).
    pub frame: u32,
    pub id: u32,
    pub tlwh: Tlwh,
    /// The conf flag (evaluated or not).
    pub considered: bool,
    /// The MOT17 class id.
    pub class: u32,
    /// Visible fraction and the visible part's bounding box.
    pub visibility: Visibility,
    /// The actor kind, `None` for a static occluder.
    pub kind: Option<Kind>,
}

/// The gt rows of `scene`, frame by frame, actors in id order, then the occluders.
pub fn ground_truth(scene: &Scene) -> Vec<GtRow> {
    let (width, height) = (f64::from(scene.width), f64::from(scene.height));
    let mut rows = Vec::new();
    for frame in 1..=scene.frames {
        let present: Vec<(usize, Tlwh)> = scene
            .actors
            .iter()
            .enumerate()
            .filter_map(|(index, actor)| scene.actor_box(actor, frame).map(|b| (index, b)))
            .collect();
        for &(index, tlwh) in &present {
            let actor = &scene.actors[index];
            let foot = tlwh.bottom();
            let mut covers: Vec<Tlwh> =
                scene.occluders.iter().filter(|o| o.rect.bottom() > foot).map(|o| o.rect).collect();
            for &(other, other_box) in &present {
                let nearer = other_box.bottom() > foot || (other_box.bottom() == foot && other < index);
                if other != index && scene.actors[other].kind.occludes() && nearer {
                    covers.push(other_box);
                }
            }
            rows.push(GtRow {
                frame,
                id: actor.id,
                tlwh,
                considered: actor.kind.considered(),
                class: actor.kind.class(),
                visibility: visibility(tlwh, &covers, width, height),
                kind: Some(actor.kind),
            });
        }
        for occluder in &scene.occluders {
            rows.push(GtRow {
                frame,
                id: occluder.id,
                tlwh: occluder.rect,
                considered: false,
                class: occluder.class,
                visibility: visibility(occluder.rect, &[], width, height),
                kind: None,
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::scenes;

    #[test]
    fn people_behind_a_pillar_become_invisible_and_reappear() {
        let scene = &scenes()[0];
        let rows = ground_truth(scene);
        let person_1: Vec<&GtRow> = rows.iter().filter(|r| r.id == 1).collect();
        assert_eq!(person_1.len(), 300);
        assert!(person_1[0].visibility.fraction > 0.999);
        assert!(person_1.iter().any(|r| r.visibility.fraction == 0.0), "pillar A hides person 1 fully");
        assert!(person_1[299].visibility.fraction > 0.999);
        let occluder_rows = rows.iter().filter(|r| r.kind.is_none()).count();
        assert_eq!(occluder_rows, 300 * scene.occluders.len());
    }
}
