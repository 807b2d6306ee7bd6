// A small log–log plot of the error estimate (reference-free relMSE) against elapsed
// time, drawn on a canvas: decades as grid lines, the series as a polyline.

export function drawErrorPlot(canvas, points) {
  const ctx = canvas.getContext('2d');
  const w = canvas.width;
  const h = canvas.height;
  const pad = { l: 42, r: 8, t: 8, b: 22 };
  ctx.clearRect(0, 0, w, h);
  ctx.font = '10px system-ui, sans-serif';
  ctx.fillStyle = '#8a93a3';
  const valid = points.filter((p) => p.t > 0 && p.e > 0 && Number.isFinite(p.e));
  if (valid.length < 1) {
    ctx.fillText('error estimate appears after 2 passes', pad.l, h / 2);
    return;
  }
  const lt = valid.map((p) => Math.log10(p.t));
  const le = valid.map((p) => Math.log10(p.e));
  let [t0, t1] = [Math.floor(Math.min(...lt)), Math.ceil(Math.max(...lt))];
  let [e0, e1] = [Math.floor(Math.min(...le)), Math.ceil(Math.max(...le))];
  if (t1 === t0) t1 = t0 + 1;
  if (e1 === e0) e1 = e0 + 1;
  const x = (v) => pad.l + ((v - t0) / (t1 - t0)) * (w - pad.l - pad.r);
  const y = (v) => h - pad.b - ((v - e0) / (e1 - e0)) * (h - pad.t - pad.b);

  ctx.strokeStyle = '#2a3140';
  ctx.lineWidth = 1;
  ctx.beginPath();
  for (let d = t0; d <= t1; ++d) {
    ctx.moveTo(x(d) + 0.5, pad.t);
    ctx.lineTo(x(d) + 0.5, h - pad.b);
    ctx.fillText(`${fmt(d)}s`, x(d) - 8, h - 6);
  }
  for (let d = e0; d <= e1; ++d) {
    ctx.moveTo(pad.l, y(d) + 0.5);
    ctx.lineTo(w - pad.r, y(d) + 0.5);
    ctx.fillText(fmt(d), 4, y(d) + 3);
  }
  ctx.stroke();

  ctx.strokeStyle = '#f5b942';
  ctx.fillStyle = '#f5b942';
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  valid.forEach((p, i) => (i ? ctx.lineTo(x(lt[i]), y(le[i])) : ctx.moveTo(x(lt[i]), y(le[i]))));
  ctx.stroke();
  const last = valid.length - 1;
  ctx.beginPath();
  ctx.arc(x(lt[last]), y(le[last]), 2.5, 0, 2 * Math.PI);
  ctx.fill();
}

function fmt(decade) {
  return decade >= 0 && decade <= 3 ? String(10 ** decade) : `1e${decade}`;
}
