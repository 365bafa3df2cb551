//! Test data: the palletizing example's cell and a recorded one-human run of it.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { CellView, ModelView, OperationView, TraceEvent } from '../api/types';

const bottles = [1, 2, 3, 4];

/** A pick-and-place named after the object it moves, as in the example. */
function move(object: string, from: string, to: string, line = 0): OperationView {
  return {
    line,
    end_line: line,
    id: object,
    template: 'pick-and-place',
    params: [
      ['object', object],
      ['from', from],
      ['to', to],
    ],
    robot_duration_s: null,
    human_duration_s: null,
    capability: null,
  };
}

/** examples/palletizing.xml as the server's ModelView shows it. */
export const palletizing: ModelView = {
  name: 'palletizing',
  description: 'Put four bottles onto the pallet and seal each with a lid.',
  robots: [{ id: 'robot-1', x: 0, y: 0, reach: 0.85 }],
  positions: [
    ...bottles.map((i) => ({ id: `bottle-in-${i}`, x: 0.2 + 0.1 * i, y: -0.4, z: null })),
    ...bottles.map((i) => ({ id: `lid-in-${i}`, x: 0.2 + 0.1 * i, y: 0.4, z: null })),
    { id: 'pallet-1', x: 0.55, y: -0.05, z: null },
    { id: 'pallet-2', x: 0.55, y: 0.05, z: null },
    { id: 'pallet-3', x: 0.65, y: -0.05, z: null },
    { id: 'pallet-4', x: 0.65, y: 0.05, z: null },
  ],
  object_types: [
    { id: 'bottle', color: '#c83232', size: 0.06 },
    { id: 'lid', color: '#f0f0f0', size: 0.05 },
  ],
  objects: [
    ...bottles.map((i) => ({ id: `bottle-${i}`, type: 'bottle', at: `bottle-in-${i}` })),
    ...bottles.map((i) => ({ id: `lid-${i}`, type: 'lid', at: `lid-in-${i}` })),
  ],
  operations: [
    ...bottles.map((i) => move(`bottle-${i}`, `bottle-in-${i}`, `pallet-${i}`)),
    ...bottles.map((i) => move(`lid-${i}`, `lid-in-${i}`, `pallet-${i}`)),
  ],
  edges: bottles.map((i) => ({ from: `bottle-${i}`, to: `lid-${i}` })),
  goal: bottles.map((i) => ({ position: `pallet-${i}`, stack: [`bottle-${i}`, `lid-${i}`] })),
};

export const palletizingCell: CellView = {
  positions: palletizing.positions,
  robots: palletizing.robots,
  object_types: palletizing.object_types,
  objects: palletizing.objects,
  initial: palletizing.objects.map((o) => ({ position: o.at, stack: [o.id] })),
  goal: palletizing.goal ?? [],
  camera: { width_m: 0.32, height_m: 0.24 },
};

/** `flexteam simulate examples/palletizing.xml --humans 1 --trace` (seed 1, strategy memory). */
export function palletizingTrace(): TraceEvent[] {
  const file = fileURLToPath(new URL('./palletizing-h1.jsonl', import.meta.url));
  return readFileSync(file, 'utf8')
    .split('\n')
    .filter((l) => l.trim().length > 0)
    .map((l) => JSON.parse(l) as TraceEvent);
}
