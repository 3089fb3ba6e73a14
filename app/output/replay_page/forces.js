// COSMOS replay page: forces as arrows and the constraints in the 3-D view (imported by replay.js).
import * as THREE from 'three';

export const ARROW_LENGTH = 0.2;  // [m] the run's largest force of a set

// Arrows from points along forces, drawn over the scene, the run's largest ARROW_LENGTH long.
// frames: per 3-D frame [x y z fx fy fz …] (an empty list: none recorded). Returns the largest
// force [N] and show(k), which poses frame k's arrows and returns how many it drew.
export function arrowLayer(scene, frames, hex) {
  let largest = 0;
  for (const f of frames) {
    for (let k = 0; k < f.length; k += 6) largest = Math.max(largest, Math.hypot(f[k + 3], f[k + 4], f[k + 5]));
  }
  const scale = largest > 0 ? ARROW_LENGTH / largest : 0;
  const count = frames.length ? Math.max(...frames.map((f) => f.length / 6)) : 0;
  const arrows = [];
  for (let i = 0; i < count; ++i) {
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1, hex);
    for (const part of [arrow.line, arrow.cone]) {
      Object.assign(part.material, { depthTest: false, transparent: true });
      part.renderOrder = 11;
    }
    arrow.visible = false;
    scene.add(arrow);
    arrows.push(arrow);
  }
  const force = new THREE.Vector3();
  const show = (k) => {
    const f = frames.length ? frames[k] : [];
    let shown = 0;
    arrows.forEach((arrow, i) => {
      force.set(f[6 * i + 3], f[6 * i + 4], f[6 * i + 5]);
      const length = scale * force.length();
      arrow.visible = 6 * i < f.length && length > 0;
      if (!arrow.visible) return;
      arrow.position.set(f[6 * i], f[6 * i + 1], f[6 * i + 2]);
      arrow.setDirection(force.normalize());
      arrow.setLength(length, Math.min(0.04, 0.4 * length), Math.min(0.02, 0.2 * length));
      ++shown;
    });
    return shown;
  };
  return { largest, show };
}

// Constraints (the paper's red lines): where the held frame origin may move — a plane through the
// anchor normal to one held direction, a line along the free direction of two, a point for three;
// lines and planes reach `half` [m] from the anchor.
export function addConstraints(scene, constraints, half) {
  const line = new THREE.LineBasicMaterial({ color: 0xe00000 });
  const face = new THREE.MeshBasicMaterial({
    color: 0xe00000, transparent: true, opacity: 0.12, side: THREE.DoubleSide, depthWrite: false,
  });
  for (const c of constraints) {
    const a = new THREE.Vector3(...c.anchor);
    const free = [0, 1, 2].filter((i) => !c.held[i])
      .map((i) => new THREE.Vector3().setComponent(i, half));
    if (free.length === 1) {
      scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(
        [a.clone().sub(free[0]), a.clone().add(free[0])]), line));
    } else if (free.length === 2) {
      const corners = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([i, j]) =>
        a.clone().addScaledVector(free[0], i).addScaledVector(free[1], j));
      scene.add(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(corners), line));
      const plane = new THREE.BufferGeometry().setFromPoints(corners);
      plane.setIndex([0, 1, 2, 0, 2, 3]);
      scene.add(new THREE.Mesh(plane, face));
    } else {
      const dot = new THREE.Mesh(new THREE.SphereGeometry(0.015, 16, 8),
        new THREE.MeshBasicMaterial({ color: 0xe00000 }));
      dot.position.copy(a);
      scene.add(dot);
    }
  }
}
