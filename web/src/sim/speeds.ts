//! Replay speeds: the usual few, and faster ones for a long run (an imported graph timed in
//! hours), so that a run of days can still be watched in a minute.

const USUAL = [0.5, 1, 2, 5, 10, 20];
/** At the fastest speed offered, a replay lasts at most this long. */
const FASTEST_REPLAY_S = 20;
/** The player starts at 2×, or, for a long run, at the slowest speed that shows it in this. */
const FIRST_REPLAY_S = 60;

/** The speeds offered for a run of `durationS` simulated seconds, slowest first: 1-2-5 steps. */
export function speedsFor(durationS: number): number[] {
  const out = [...USUAL];
  if (!Number.isFinite(durationS)) return out;
  for (;;) {
    const last = out[out.length - 1]!;
    if (durationS / last <= FASTEST_REPLAY_S) return out;
    // 20, 50, 100, 200, 500, …: a 2 becomes a 5, anything else doubles.
    const mantissa = last / 10 ** Math.floor(Math.log10(last));
    out.push(Math.round(last * (Math.abs(mantissa - 2) < 1e-9 ? 2.5 : 2)));
  }
}

/** The speed a replay starts at, one of `speeds`. */
export function firstSpeed(speeds: readonly number[], durationS: number): number {
  return speeds.find((v) => v >= 2 && durationS / v <= FIRST_REPLAY_S) ?? speeds[speeds.length - 1]!;
}

/** "20×", "5,000×". */
export function speedLabel(v: number): string {
  return `${v.toLocaleString('en')}×`;
}
