// The replay clock: recorded time advances by speed x wall-clock time (performance.now), not by
// frames, so a slow frame rate shows fewer frames of the same motion.

export const MIN_SPEED = 0.1;
export const MAX_SPEED = 10;

export class Player {
  constructor(t0, t1, now = () => performance.now()) {
    this.t0 = t0;
    this.t1 = t1;
    this.now = now;
    this.rate = 1;
    this.playing = false;
    this.anchorTime = t0;
    this.anchorWall = 0;
  }

  time() {
    if (!this.playing) return this.anchorTime;
    const t = this.anchorTime + (this.rate * (this.now() - this.anchorWall)) / 1000;
    if (t >= this.t1) {
      this.playing = false;
      this.anchorTime = this.t1;
      return this.t1;
    }
    return t;
  }

  play() {
    if (this.playing) return;
    // At the end, play starts again from the beginning.
    this.anchorTime = this.anchorTime >= this.t1 ? this.t0 : this.anchorTime;
    this.anchorWall = this.now();
    this.playing = this.t1 > this.t0;
  }

  pause() {
    this.anchorTime = this.time();
    this.playing = false;
  }

  seek(t) {
    if (typeof t !== "number" || !Number.isFinite(t)) throw new RangeError(`seek(${t}): not a finite time`);
    this.anchorTime = Math.min(Math.max(t, this.t0), this.t1);
    this.anchorWall = this.now();
  }

  setSpeed(s) {
    if (typeof s !== "number" || !(s >= MIN_SPEED && s <= MAX_SPEED)) {
      throw new RangeError(`setSpeed(${s}): the speed is ${MIN_SPEED} to ${MAX_SPEED} times real time`);
    }
    this.anchorTime = this.time();
    this.anchorWall = this.now();
    this.rate = s;
  }
}
