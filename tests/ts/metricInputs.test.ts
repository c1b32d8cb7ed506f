/** Bad input to the metrics gets a MetricInputError that names the problem, as in Python. */
import { describe, expect, it } from 'vitest';
import {
  MetricInputError,
  fingerErrorDeg,
  maxJointStep,
  meanJointErrorCm,
  scoreWithoutPenalty,
  toSequence,
  toTipSequence,
  torsoPenetration,
  waveSwings,
  type TipSequence,
} from '../../src/metrics/index.ts';

const frames = (n: number, joints = 10, v = 1) =>
  Array.from({ length: n }, () => Array.from({ length: joints }, () => [v, v, v]));
const good = toSequence(frames(12), 'positions');
const tips = (n: number, left = [0.3, -0.2, 0.1], right = [-0.3, -0.2, 0.1]): TipSequence =>
  toTipSequence(
    Array.from({ length: n }, () => [left, right]),
    'tips',
  );

const throws = (f: () => unknown, message: RegExp) => {
  expect(f).toThrow(MetricInputError);
  expect(f).toThrow(message);
};

describe('the metrics beside the score refuse bad input by name', () => {
  it('pairs of different lengths', () => {
    const short = toSequence(frames(11), 'gen');
    throws(() => scoreWithoutPenalty(short, good), /11 frames but ref has 12/);
    throws(() => meanJointErrorCm(short, good), /11 frames but ref has 12/);
  });
  it('too few frames', () => {
    throws(() => maxJointStep(toSequence(frames(1), 'positions')), /at least 2 frames, got 1/);
    const empty = { frames: 0, data: new Float64Array(0) };
    throws(() => waveSwings(empty, 'left'), /at least 1 frames, got 0/);
    throws(() => torsoPenetration(empty), /at least 1 frames, got 0/);
  });
  it('a bad arm', () => {
    throws(() => waveSwings(good, 'middle' as 'left'), /arm must be 'left' or 'right'/);
    throws(() => fingerErrorDeg(good, tips(12), [0, 0, 0], 'both' as 'left'), /arm must be/);
  });
  it('fingertips of the wrong shape, length or values', () => {
    throws(() => toTipSequence(frames(3, 3), 'tips'), /tips: frame 0 must hold 2 fingertips/);
    throws(
      () =>
        toTipSequence(
          [
            [
              [0, 0, 0],
              [0, 0],
            ],
          ],
          'tips',
        ),
      /tips: frame 0 fingertip 1 must be/,
    );
    throws(
      () => toTipSequence({}, 'tips'),
      /tips: expected an array of frames \[frames\]\[2\]\[3\]/,
    );
    const nan = frames(4, 2) as unknown[][][];
    nan[2][1][0] = null;
    throws(() => toTipSequence(nan, 'tips'), /tips: frame 2 holds NaN, Infinity or a non-number/);
    throws(
      () => fingerErrorDeg(good, tips(11), [0, 0, 0], 'left'),
      /positions have 12 frames but tips has 11/,
    );
    const bent = tips(12);
    bent.data[40] = Number.NaN;
    throws(() => fingerErrorDeg(good, bent, [0, 0, 0], 'left'), /tips: frame 6 holds NaN/);
    throws(
      () => fingerErrorDeg(good, { frames: 12, data: new Float64Array(12 * 5) }, [0, 0, 0], 'left'),
      /tips: expected shape \[frames\]\[2\]\[3\]/,
    );
  });
  it('a target or fingertip that gives no direction', () => {
    throws(() => fingerErrorDeg(good, tips(12), [0, Infinity, 0], 'right'), /three finite/);
    throws(
      () => fingerErrorDeg(good, tips(12), [1, 1, 1], 'left'),
      /target is at the index finger/,
    );
    throws(
      () => fingerErrorDeg(good, tips(12, [0, 0, 0], [1, 1, 1]), [0, 0, 0], 'right'),
      /the right fingertip is at the index base at frame 5/,
    );
  });
});
