/**
 * A fixed-timestep clock: the agents step at the models' rate (30 Hz) whatever the display's,
 * so a gesture of N frames lasts N / 30 s at 60 Hz, at 144 Hz or through a stutter. Time comes
 * in as display deltas; whole steps are owed, up to a cap, and what a long stall owes beyond
 * the cap is dropped (and counted) rather than run in a burst. The time into the next step is
 * the fraction a display interpolates by.
 */
export class StepClock {
  /** Steps dropped because more were owed than the cap. */
  dropped = 0;
  private owed = 0;
  /** Seconds into the step after the owed ones. */
  private elapsed = 0;

  constructor(
    readonly stepSeconds: number,
    readonly maxOwed: number,
  ) {
    if (!(stepSeconds > 0) || !Number.isFinite(stepSeconds))
      throw new Error(`the step must last a positive number of seconds, not ${stepSeconds}`);
    if (!Number.isInteger(maxOwed) || maxOwed < 1)
      throw new Error(`the cap on owed steps must be a positive integer, not ${maxOwed}`);
  }

  /** Adds `seconds` of display time. */
  advance(seconds: number): void {
    if (!Number.isFinite(seconds) || seconds < 0)
      throw new Error(`the time since the last update must be seconds >= 0, not ${seconds}`);
    this.elapsed += seconds;
    // A hair of slack so that, say, two 1/60 s deltas make one 1/30 s step despite rounding.
    // Counts stay exact integers: a stall of any length owes at most MAX_SAFE_INTEGER steps.
    const steps = Math.min(
      Math.floor(this.elapsed / this.stepSeconds + 1e-9),
      Number.MAX_SAFE_INTEGER,
    );
    this.elapsed =
      steps === Number.MAX_SAFE_INTEGER ? 0 : Math.max(0, this.elapsed - steps * this.stepSeconds);
    this.owed += steps;
    if (this.owed > this.maxOwed) {
      this.dropped = Math.min(Number.MAX_SAFE_INTEGER, this.dropped + (this.owed - this.maxOwed));
      this.owed = this.maxOwed;
    }
  }

  /** Takes one owed step, if any. */
  take(): boolean {
    if (this.owed === 0) return false;
    this.owed -= 1;
    return true;
  }

  /** How far into the next step the display is, in [0, 1]. */
  get fraction(): number {
    return Math.min(1, this.elapsed / this.stepSeconds);
  }
}
