export const COLOURS = ["#e4572e", "#1f77b4", "#2ca02c"];  // axis 1, 2, 3: the scope's lines, the rails

// A canvas sized to its box at the display's pixel ratio, cleared, with its
// 2D context drawing in CSS pixels: [context, width, height].
export function fit(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const g = canvas.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  return [g, w, h];
}
