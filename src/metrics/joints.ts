/**
 * Where each arm's joints sit in a PositionSequence frame (the rig's descriptionJoints): per side
 * Shoulder (collar), Arm (shoulder), ForeArm (elbow), Hand (wrist), HandIndex1 (index base), left
 * then right; as metrics.py's SIDE, ELBOW, WRIST, INDEX. Read by the metrics and by the importer's
 * labels and flags (src/import/jointPositions.ts), not exported by the package.
 */
export const SIDE = { left: 0, right: 5 } as const;
export const TIP_SIDE = { left: 0, right: 1 } as const;
export const COLLAR = 0,
  SHOULDER = 1,
  ELBOW = 2,
  WRIST = 3,
  INDEX = 4;
