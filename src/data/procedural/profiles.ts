/** Time profiles for gesture phases: minimum-jerk reach, overshoot and settle, bumps. */

/** Minimum-jerk position profile on [0, 1]: 10 u^3 - 15 u^4 + 6 u^5 (bell-shaped velocity). */
export function minimumJerk(u: number): number {
  const x = Math.min(1, Math.max(0, u));
  return x * x * x * (10 + x * (-15 + 6 * x));
}

/**
 * A reach that passes its goal by `overshoot` (a fraction) and settles back: minimum jerk to
 * 1 + overshoot over `reach`, then minimum jerk back to 1 over `settle` (fractions of the span).
 */
export function reachWithOvershoot(u: number, overshoot: number, settleFraction: number): number {
  const reachEnd = 1 - settleFraction;
  if (u <= reachEnd) return (1 + overshoot) * minimumJerk(u / reachEnd);
  return 1 + overshoot - overshoot * minimumJerk((u - reachEnd) / settleFraction);
}

/** sin(pi u) on [0, 1], zero outside: a smooth bump that peaks mid-transit. */
export function bump(u: number): number {
  return u <= 0 || u >= 1 ? 0 : Math.sin(Math.PI * u) ** 2;
}
