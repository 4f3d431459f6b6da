// Camera-facing labels and markers drawn into canvas textures (crisp at 2× and never hidden by the body).
import * as THREE from 'three';

function canvasSprite(draw, { size, depthTest = true, renderOrder = 0 }) {
  const px = 128;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = px;
  const ctx = canvas.getContext('2d');
  draw(ctx, px);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.anisotropy = 4;
  const material = new THREE.SpriteMaterial({ map: texture, depthTest, depthWrite: false, transparent: true, toneMapped: false });
  const sprite = new THREE.Sprite(material);
  sprite.scale.set(size, size, 1);
  sprite.renderOrder = renderOrder;
  return sprite;
}

export function textSprite(text, { color = '#ffffff', size = 1 } = {}) {
  return canvasSprite((ctx, px) => {
    ctx.font = `600 ${px * 0.7}px system-ui, sans-serif`;
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.lineWidth = px * 0.08;
    ctx.strokeStyle = 'rgba(10,12,16,0.85)';
    ctx.strokeText(text, px / 2, px / 2);
    ctx.fillStyle = color;
    ctx.fillText(text, px / 2, px / 2);
  }, { size });
}

/** The paper's centroid star: a five-pointed star, drawn through the body so it is always visible. */
export function starSprite({ color = '#ffe066', size = 1 } = {}) {
  return canvasSprite((ctx, px) => {
    const c = px / 2;
    ctx.beginPath();
    for (let i = 0; i < 10; i++) {
      const r = (i % 2 === 0 ? 0.46 : 0.19) * px;
      const a = -Math.PI / 2 + (i * Math.PI) / 5;
      ctx.lineTo(c + r * Math.cos(a), c + r * Math.sin(a));
    }
    ctx.closePath();
    ctx.lineJoin = 'round';
    ctx.lineWidth = px * 0.06;
    ctx.strokeStyle = 'rgba(20,16,8,0.9)';
    ctx.stroke();
    ctx.fillStyle = color;
    ctx.fill();
  }, { size, depthTest: false, renderOrder: 10 });
}
