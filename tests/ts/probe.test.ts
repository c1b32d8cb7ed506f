/**
 * `rlanimate probe`: its targets (within the ranges, off the body, seeded), and the command on
 * the tiny fixture agent (structure and determinism only: its numbers mean nothing).
 */
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { probeTargets, PROBE_RANGES } from '../../src/eval/probe.ts';
import { shoulderRestPosition } from '../../src/rig/objective.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { cli } from '../support/cliRun.ts';
import { repoRoot } from '../support/helpers.ts';

const tiny = join(repoRoot, 'tests/fixtures/agent-tiny');

describe('probe targets', () => {
  it('lie within the ranges from their shoulder, alternate arms, avoid the body and repeat by seed', async () => {
    const targets = probeTargets(rig, 300, 3);
    expect(targets.map((t) => t.arm).slice(0, 4)).toEqual(['left', 'right', 'left', 'right']);
    for (const { arm, target, distance, side } of targets) {
      const s = shoulderRestPosition(rig, arm);
      const d = [target[0] - s[0], target[1] - s[1], target[2] - s[2]];
      expect(Math.hypot(...d)).toBeCloseTo(distance, 9);
      expect(distance).toBeGreaterThanOrEqual(PROBE_RANGES.distance[0] - 1e-6);
      expect(distance).toBeLessThanOrEqual(PROBE_RANGES.distance[1] + 1e-6);
      const elevation = (Math.asin(d[1] / distance) * 180) / Math.PI;
      expect(elevation).toBeGreaterThanOrEqual(-60 - 1e-6);
      expect(elevation).toBeLessThanOrEqual(75 + 1e-6);
      // Azimuth from 45 degrees across the body to 90 on the arm's own side (+x is the left).
      const own = arm === 'left' ? 1 : -1;
      const azimuth = (Math.atan2(own * d[0], d[2]) * 180) / Math.PI;
      expect(azimuth).toBeGreaterThanOrEqual(-45 - 1e-6);
      expect(azimuth).toBeLessThanOrEqual(90 + 1e-6);
      expect(side).toBe(own * target[0] >= 0 ? 'own' : 'across');
      // Off the body: clear of the torso's axis through the hips.
      expect(Math.hypot(target[0], target[2]) > 0.15 || target[1] > 0.85 || target[1] < -0.2).toBe(
        true,
      );
    }
    // Log-uniform in distance: a third within 0.7 m; some across the body.
    expect(targets.filter((t) => t.distance < 0.7).length).toBeGreaterThan(70);
    expect(targets.filter((t) => t.side === 'across').length).toBeGreaterThan(20);
    expect(probeTargets(rig, 50, 3)).toEqual(targets.slice(0, 50));
    expect(probeTargets(rig, 50, 4)).not.toEqual(targets.slice(0, 50));
    expect(() => probeTargets(rig, 100_001, 1)).toThrow(
      'targets must be an integer from 1 to 100000',
    );
  });
});

describe('rlanimate probe', () => {
  it('reports every point style, every wave style, arm and exaggeration, and both lengths, the same twice', async () => {
    const a = await cli('probe', '--models', tiny, '--targets', '12', '--json');
    expect(a.status, a.stderr).toBe(0);
    const r = JSON.parse(a.stdout);
    expect(r.pointing.map((p: { style: string }) => p.style)).toEqual([
      'tiny-point-a',
      'tiny-point-b',
    ]);
    expect(
      r.pointing.every(
        (p: { targets: number; medianDeg: number }) =>
          p.targets === 12 && p.medianDeg >= 0 && p.medianDeg <= 180,
      ),
    ).toBe(true);
    expect(r.pointingAll.targets).toBe(24);
    // The finger's error by distance band and side adds up to every target.
    const bands = Object.values(r.pointingAll.bands) as { targets: number }[];
    expect(Object.keys(r.pointingAll.bands)).toEqual(['0.3-0.5', '0.5-0.7', '0.7-1', '1-3']);
    expect(bands.reduce((n, b) => n + b.targets, 0)).toBe(24);
    expect(r.pointingAll.sides.own.targets + r.pointingAll.sides.across.targets).toBe(24);
    expect(r.pointingAll.holdDriftCm.max).toBeGreaterThanOrEqual(r.pointingAll.holdDriftCm.median);
    for (const w of r.waves) {
      expect(Number.isFinite(w.wristTravelCm) && Number.isFinite(w.faceClearanceCm)).toBe(true);
      // Either hand's depth in the head is at least the waving hand's.
      expect(w.handHeadPenetrationCm).toBeGreaterThanOrEqual(
        Math.max(0, -w.faceClearanceCm) - 1e-9,
      );
    }
    expect(r.waves).toHaveLength(1 * 2 * 3);
    expect(r.durations.map((d: { scale: number }) => d.scale)).toEqual([
      0.4, 0.4, 0.4, 1.5, 1.5, 1.5,
    ]);
    const b = await cli('probe', '--models', tiny, '--targets', '12', '--json');
    expect(b.stdout).toBe(a.stdout);
  });

  it('refuses bad input with one line and exit code 2', async () => {
    for (const [args, message] of [
      [['probe'], 'usage: rlanimate probe'],
      [
        ['probe', '--models', tiny, '--targets', '0'],
        '--targets must be an integer from 1 to 100000',
      ],
      [['probe', '--models', '/nonexistent/models'], '--models /nonexistent/models'],
    ] as const) {
      const r = await cli(...args);
      expect(r.status).toBe(2);
      expect(r.stderr).toContain(message);
      expect(r.stderr.trim().split('\n')).toHaveLength(1);
    }
  });
});
