/**
 * Once before any test file: the dataset built from ../shared/mixamo, which several files read,
 * so that parallel workers do not each build it.
 */
import { haveShared, mixamoDataset } from './support/mixamoData.ts';

export function setup(): void {
  if (haveShared) mixamoDataset();
}
