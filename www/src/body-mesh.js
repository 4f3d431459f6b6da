// The paper's parallelepiped a × b × c (section 5): body frame at the centroid, axes along the edges. As in the
// paper's figures, a small square is drawn on one face (+z, set off towards the +x+y corner so that it reads
// the full orientation, not only which face is up) and the centroid is starred.
import * as THREE from 'three';
import { starSprite } from './sprites.js';

const unitBox = new THREE.BoxGeometry(1, 1, 1);
const unitEdges = new THREE.EdgesGeometry(unitBox);
const unitSquare = new THREE.PlaneGeometry(1, 1);

/**
 * One drawn body. `style`: { color, opacity (1 = solid), edges (colour), star (bool), shadow (bool) }.
 * Opaque bodies cast shadows; translucent ones (the paper's second method, ghosts) do not write depth so that
 * what is behind them stays visible.
 */
export class BodyView {
  constructor(style) {
    this.group = new THREE.Group();
    const translucent = style.opacity < 1;
    this.material = new THREE.MeshStandardMaterial({
      color: style.color,
      roughness: 0.42,
      metalness: 0.05,
      transparent: translucent,
      opacity: style.opacity,
      depthWrite: !translucent,
      polygonOffset: true,
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    });
    this.box = new THREE.Mesh(unitBox, this.material);
    this.box.castShadow = style.shadow ?? !translucent;
    this.box.receiveShadow = !translucent;
    this.edgeMaterial = new THREE.LineBasicMaterial({
      color: style.edges ?? 0x0b0d10,
      transparent: true,
      opacity: translucent ? Math.min(1, style.opacity * 2.2) : 0.7,
    });
    this.edges = new THREE.LineSegments(unitEdges, this.edgeMaterial);
    this.squareMaterial = new THREE.MeshBasicMaterial({
      color: style.square ?? 0x15181d,
      transparent: translucent,
      opacity: translucent ? Math.min(1, style.opacity * 2) : 1,
      side: THREE.DoubleSide,
      depthWrite: !translucent,
    });
    this.square = new THREE.Mesh(unitSquare, this.squareMaterial);
    this.group.add(this.box, this.edges, this.square);
    if (style.star) {
      this.star = starSprite({ color: style.starColor ?? '#ffe066' });
      this.group.add(this.star);
    }
    this.group.matrixAutoUpdate = false;
    this.setSize([1, 1, 1]);
  }

  setSize([a, b, c]) {
    this.box.scale.set(a, b, c);
    this.edges.scale.set(a, b, c);
    const side = 0.32 * Math.min(a, b);
    this.square.scale.set(side, side, 1);
    // Off-centre on the +z face, a hair above it so it never z-fights.
    this.square.position.set(a * 0.22, b * 0.22, c / 2 + Math.max(a, b, c) * 0.002);
    if (this.star) {
      const s = Math.max(0.35, 0.22 * Math.cbrt(a * b * c) + 0.06 * Math.max(a, b, c));
      this.star.scale.set(s, s, 1);
    }
  }

  /** Sets the pose from a column-major 4×4 (the package's pose buffer layout). */
  setMatrix(matrix) {
    this.group.matrix.copy(matrix);
    this.group.matrixWorldNeedsUpdate = true;
  }

  set visible(value) {
    this.group.visible = value;
  }

  get visible() {
    return this.group.visible;
  }

  dispose() {
    this.material.dispose();
    this.edgeMaterial.dispose();
    this.squareMaterial.dispose();
    if (this.star) {
      this.star.material.map.dispose();
      this.star.material.dispose();
    }
  }
}
