// The plot panels under the scene (canvas 2D): curves drawn once per size on one canvas, the
// time cursor on a second canvas above it; pressing or dragging on a panel seeks.

const DEG = 180 / Math.PI;
const PAD = { left: 46, right: 10, top: 22, bottom: 22 };

// Round tick spacing for a span divided in about n parts.
function step(span, n) {
  const raw = span / n;
  const p = 10 ** Math.floor(Math.log10(raw));
  const m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

function label(v, s) {
  const digits = Math.max(0, -Math.floor(Math.log10(s) + 1e-9));
  return v.toFixed(digits);
}

class Panel {
  constructor(parent, spec, data, seek) {
    this.spec = spec;
    this.data = data;
    this.el = document.createElement("div");
    this.el.className = "plot";
    this.el.dataset.panel = spec.id;
    this.curves = document.createElement("canvas");
    this.cursor = document.createElement("canvas");
    this.el.append(this.curves, this.cursor);
    parent.appendChild(this.el);
    const series = spec.series.filter((s) => data.has(s.column));
    this.series = series.map((s) => ({ ...s, values: data.columns[s.column] }));
    let lo = Infinity;
    let hi = -Infinity;
    for (const s of this.series) {
      for (const v of s.values) {
        lo = Math.min(lo, v * s.scale);
        hi = Math.max(hi, v * s.scale);
      }
    }
    for (const v of spec.marks || []) {
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
    if (!(hi >= lo)) {
      lo = 0;
      hi = 0;
    }
    // A curve that hardly moves (a heading of 1e-16 rad) is drawn flat, not magnified.
    if (hi - lo < spec.minSpan) {
      const c = (hi + lo) / 2;
      lo = c - spec.minSpan / 2;
      hi = c + spec.minSpan / 2;
    }
    const margin = 0.06 * (hi - lo);
    this.lo = lo - margin;
    this.hi = hi + margin;
    const pick = (e) => {
      const r = this.cursor.getBoundingClientRect();
      seek(this.timeAt(e.clientX - r.left));
    };
    this.cursor.addEventListener("pointerdown", (e) => {
      this.cursor.setPointerCapture(e.pointerId);
      pick(e);
    });
    this.cursor.addEventListener("pointermove", (e) => {
      if (e.buttons & 1) pick(e);
    });
  }

  timeAt(px) {
    const d = this.data;
    const w = this.width - PAD.left - PAD.right;
    return d.t0 + ((px - PAD.left) / w) * (d.t1 - d.t0);
  }

  x(t) {
    const d = this.data;
    const span = d.t1 - d.t0 || 1;
    return PAD.left + ((t - d.t0) / span) * (this.width - PAD.left - PAD.right);
  }

  y(v) {
    return PAD.top + ((this.hi - v) / (this.hi - this.lo)) * (this.height - PAD.top - PAD.bottom);
  }

  // Draws the axes and curves for the panel's current size.
  draw() {
    const ratio = window.devicePixelRatio || 1;
    this.width = this.el.clientWidth;
    this.height = this.el.clientHeight;
    for (const c of [this.curves, this.cursor]) {
      c.width = Math.round(this.width * ratio);
      c.height = Math.round(this.height * ratio);
      c.getContext("2d").setTransform(ratio, 0, 0, ratio, 0, 0);
    }
    const g = this.curves.getContext("2d");
    const d = this.data;
    g.font = "11px sans-serif";
    g.fillStyle = "#222";
    g.fillText(`${this.spec.title} [${this.spec.unit}]`, PAD.left, 14);
    g.strokeStyle = "#ddd";
    g.fillStyle = "#555";
    g.lineWidth = 1;
    const ys = step(this.hi - this.lo, 4);
    for (let v = Math.ceil(this.lo / ys) * ys; v <= this.hi; v += ys) {
      const y = Math.round(this.y(v)) + 0.5;
      g.beginPath();
      g.moveTo(PAD.left, y);
      g.lineTo(this.width - PAD.right, y);
      g.stroke();
      g.fillText(label(v, ys), 2, y + 4);
    }
    const ts = step(d.t1 - d.t0 || 1, 6);
    for (let t = Math.ceil(d.t0 / ts) * ts; t <= d.t1; t += ts) {
      const x = Math.round(this.x(t)) + 0.5;
      g.beginPath();
      g.moveTo(x, PAD.top);
      g.lineTo(x, this.height - PAD.bottom);
      g.stroke();
      g.fillText(label(t, ts), x - 8, this.height - 6);
    }
    if (this.series.length === 0) {
      g.fillText("not in this recording", PAD.left + 10, this.height / 2);
    }
    g.setLineDash([4, 3]);
    g.strokeStyle = "#c00";
    for (const v of this.spec.marks || []) {
      g.beginPath();
      g.moveTo(PAD.left, this.y(v));
      g.lineTo(this.width - PAD.right, this.y(v));
      g.stroke();
    }
    if (d.fall) {
      g.beginPath();
      g.moveTo(this.x(d.fall.time), PAD.top);
      g.lineTo(this.x(d.fall.time), this.height - PAD.bottom);
      g.stroke();
    }
    g.setLineDash([]);
    let legend = PAD.left + 150;
    for (const s of this.series) {
      g.strokeStyle = s.color;
      g.lineWidth = 1.5;
      g.setLineDash(s.dash || []);
      g.beginPath();
      // Rows that fall on one pixel column are drawn as their lowest and highest value (the
      // envelope of the full curve, every peak kept) at a cost that does not grow with the run.
      let column = null;
      let lo = 0;
      let hi = 0;
      let first = true;
      const flush = () => {
        if (column === null) return;
        if (first) g.moveTo(column, lo);
        else g.lineTo(column, lo);
        if (hi !== lo) g.lineTo(column, hi);
        first = false;
      };
      for (let k = 0; k < d.n; k++) {
        const x = Math.round(this.x(d.time[k]) * 2) / 2;
        const y = this.y(s.values[k] * s.scale);
        if (x !== column) {
          flush();
          column = x;
          lo = y;
          hi = y;
        } else {
          lo = Math.min(lo, y);
          hi = Math.max(hi, y);
        }
      }
      flush();
      g.stroke();
      g.setLineDash([]);
      g.fillStyle = s.color;
      g.fillText(s.label, legend, 14);
      legend += g.measureText(s.label).width + 14;
    }
  }

  drawCursor(t) {
    const g = this.cursor.getContext("2d");
    g.clearRect(0, 0, this.width, this.height);
    const x = Math.round(this.x(t)) + 0.5;
    g.strokeStyle = "#000";
    g.lineWidth = 1;
    g.beginPath();
    g.moveTo(x, PAD.top - 4);
    g.lineTo(x, this.height - PAD.bottom);
    g.stroke();
  }
}

// The four panels of the README's SVG plots: tilt, position, heading, wheel speeds.
export function panels(data) {
  const limit = data.fallLimit * DEG;
  return [
    {
      id: "tilt",
      title: "tilt",
      unit: "deg",
      minSpan: 1,
      series: [
        { column: "theta_x", label: "theta_x", color: "#d62728", scale: DEG },
        { column: "theta_y", label: "theta_y", color: "#1f77b4", scale: DEG },
      ],
      marks: data.fall ? [limit, -limit] : [],
    },
    {
      id: "position",
      title: "ball position",
      unit: "m",
      minSpan: 0.05,
      series: [
        { column: "x_k", label: "x_k", color: "#1f77b4", scale: 1 },
        { column: "y_k", label: "y_k", color: "#d62728", scale: 1 },
        { column: "x_ref", label: "x_ref", color: "#1f77b4", scale: 1, dash: [5, 3] },
        { column: "y_ref", label: "y_ref", color: "#d62728", scale: 1, dash: [5, 3] },
      ],
    },
    {
      id: "heading",
      title: "heading",
      unit: "deg",
      minSpan: 2,
      series: [
        { column: "theta_z", label: "theta_z", color: "#2ca02c", scale: DEG },
        { column: "theta_z_ref", label: "theta_z_ref", color: "#2ca02c", scale: DEG, dash: [5, 3] },
      ],
    },
    {
      id: "wheels",
      title: "wheel speeds",
      unit: "rad/s",
      minSpan: 1,
      series: [
        { column: "psi_dot_1", label: "psi_dot_1", color: "#d62728", scale: 1 },
        { column: "psi_dot_2", label: "psi_dot_2", color: "#2ca02c", scale: 1 },
        { column: "psi_dot_3", label: "psi_dot_3", color: "#1f77b4", scale: 1 },
      ],
    },
  ];
}

export class Plots {
  constructor(parent, data, seek) {
    this.panels = panels(data).map((spec) => new Panel(parent, spec, data, seek));
    this.draw();
  }

  draw() {
    for (const p of this.panels) p.draw();
  }

  cursor(t) {
    for (const p of this.panels) p.drawCursor(t);
  }
}
