//! Placing the drawing's floating labels (a person's "human-1: lid-2", what a camera saw)
//! where they cover no position name, no other label and as little of the table as can be;
//! a name or a hand's label that has no such place is left out (its tooltip still gives it).

/** An axis-aligned box in SVG units. */
export interface Box {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** Something a label should not cover, and how much covering it costs per unit of area. */
export interface Obstacle {
  box: Box;
  weight: number;
}

export function overlapArea(a: Box, b: Box): number {
  const w = Math.min(a.x + a.width, b.x + b.width) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.height, b.y + b.height) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

/** Covering another label or a name hides text: nothing is worse, except leaving the view. */
export const COVER_TEXT = 1;
/** A position's square or an object under a label can still be made out around it. */
export const COVER_PLACE = 0.25;
const OUTSIDE = 4;

/**
 * For each label (a list of candidate boxes, the preferred first), the index of the
 * candidate chosen: the one that covers the least, weighted, of the obstacles, of the
 * labels placed before it and of what lies outside `view`; ties go to the earlier
 * candidate, so a label stays where it always was when nothing is in its way.
 */
export function placeLabels(
  labels: readonly (readonly Box[])[],
  obstacles: readonly Obstacle[],
  view: Box,
  /** A cost of its own for some candidates, by label and candidate: what else they cover. */
  extra?: readonly (readonly number[])[],
): number[] {
  const placed: Obstacle[] = [];
  return labels.map((candidates, l) => {
    const best = cheapest(candidates, [obstacles, placed], view, extra?.[l]);
    if (candidates.length > 0) placed.push({ box: candidates[best], weight: COVER_TEXT });
    return best;
  });
}

/** The index of the candidate that covers the least, weighted; ties go to the earlier one. */
function cheapest(candidates: readonly Box[], obstacles: readonly (readonly Obstacle[])[], view: Box, extra?: readonly number[]): number {
  let best = 0;
  let bestCost = Infinity;
  candidates.forEach((c, i) => {
    let cost = (c.width * c.height - overlapArea(c, view)) * OUTSIDE + (extra?.[i] ?? 0);
    for (const list of obstacles) for (const o of list) cost += overlapArea(c, o.box) * o.weight;
    if (cost < bestCost - 1e-9) {
      best = i;
      bestCost = cost;
    }
  });
  return best;
}

/**
 * As `placeLabels`, taking the labels in the order of `order` (indices into `labels`), but
 * only among the candidates that touch no text (`text`, or a label kept before): a label
 * with none is left out, null. A label left out is in nobody's way, so the next ones may
 * take its room. Weighed against the squares it covers, a sliver of a name was the cheaper
 * choice, and a label that covered under a tenth of a name was kept: its line sat on the
 * name's, and the two read as one label.
 */
export function placeOrLeaveOut(
  labels: readonly (readonly Box[])[],
  obstacles: readonly Obstacle[],
  text: readonly Obstacle[],
  view: Box,
  order: readonly number[] = labels.map((_, i) => i),
): (number | null)[] {
  const kept: Obstacle[] = [];
  const out: (number | null)[] = labels.map(() => null);
  const touches = (box: Box, list: readonly Obstacle[]) => list.some((o) => overlapArea(box, o.box) > 0);
  for (const l of order) {
    const free = labels[l].flatMap((box, i) => (touches(box, text) || touches(box, kept) ? [] : [{ box, i }]));
    if (free.length === 0) continue;
    const best = free[cheapest(free.map((f) => f.box), [obstacles], view)];
    out[l] = best.i;
    kept.push({ box: best.box, weight: COVER_TEXT });
  }
  return out;
}

/** Width of a text of `chars` characters at `fontSize` in the drawing's sans-serif font: an estimate on the safe side. */
export function textWidth(chars: number, fontSize: number): number {
  return chars * fontSize * 0.62;
}

/** The box of a text drawn with its baseline at `y`, anchored at `x`. */
export function textBox(x: number, y: number, width: number, fontSize: number, anchor: 'start' | 'middle' | 'end'): Box {
  const left = anchor === 'start' ? x : anchor === 'middle' ? x - width / 2 : x - width;
  return { x: left, y: y - fontSize * 0.8, width, height: fontSize };
}

/** Where a label beside a round mark of radius `r` at (cx, cy) may go, the right side first. */
export interface Spot {
  x: number;
  y: number;
  anchor: 'start' | 'middle' | 'end';
}

export function spotsAround(cx: number, cy: number, r: number, fontSize: number): Spot[] {
  const gap = fontSize * 0.3;
  const mid = fontSize * 0.35;
  const d = (r + gap) * Math.SQRT1_2;
  return [
    { x: cx + r + gap, y: cy + mid, anchor: 'start' },
    { x: cx - r - gap, y: cy + mid, anchor: 'end' },
    { x: cx, y: cy - r - gap - fontSize * 0.2, anchor: 'middle' },
    { x: cx, y: cy + r + gap + fontSize * 0.8, anchor: 'middle' },
    { x: cx + d, y: cy - d, anchor: 'start' },
    { x: cx + d, y: cy + d + fontSize * 0.8, anchor: 'start' },
    { x: cx - d, y: cy - d, anchor: 'end' },
    { x: cx - d, y: cy + d + fontSize * 0.8, anchor: 'end' },
  ];
}

/** What the replay draws that its labels must work around, in SVG units. */
export interface LabelScene {
  /** Position centres and ids; their names are drawn when `names` is set. */
  positions: readonly { id: string; at: { x: number; y: number } }[];
  names: boolean;
  /** Half the side of a position's square, and how far below its centre its name's baseline lies when under it. */
  placeHalf: number;
  nameBaseline: number;
  /** Robot bases: their names are drawn under them. */
  robots: readonly { id: string; at: { x: number; y: number } }[];
  /** What a camera saw at a position: a small tag at its square. */
  seen: readonly { position: string; at: { x: number; y: number }; label: string }[];
  /** People's hands: a disc with a label beside it; the labels of those at work (`active`) are placed first. */
  hands: readonly { id: string; at: { x: number; y: number }; label: string; active?: boolean }[];
  handRadius: number;
  /** The drawing's 1em (what 12 screen pixels are in SVG units). */
  font: number;
  /** What is on screen. */
  view: Box;
}

export interface LabelLayout {
  /**
   * Where each position's name goes, by position: none when `names` is not set, nor for a
   * name that would cover another one wherever it went.
   */
  names: Map<string, Spot>;
  /** Top-left corner of each seen tag, by position; its size is `tagSize`. */
  seen: Map<string, { x: number; y: number }>;
  /**
   * Where each hand's label goes, by agent: none for a label that would cover another label
   * or a name wherever it went (a crowd of people at one pallet); the disc's tooltip gives it.
   */
  hands: Map<string, Spot>;
}

/** Font sizes (in em) of the labels, as the stylesheet draws them. */
export const NAME_EM = 0.8;
/** A name covering more than this share of itself with another name is not drawn. */
export const HIDDEN_NAME_SHARE = 0.1;
export const TAG_EM = 0.62;
export const HAND_EM = 0.75;

export function tagSize(label: string, font: number): { width: number; height: number } {
  return { width: textWidth(label.length, font * TAG_EM) + font * 0.5, height: font * 0.85 };
}

/**
 * Where a position's name may go: under its square, where it always was, else beside it
 * (right, then left) or above it.
 */
export function nameSpots(at: { x: number; y: number }, half: number, baseline: number, size: number): Spot[] {
  return [{ x: at.x, y: at.y + baseline, anchor: 'middle' }, ...spotsAround(at.x, at.y, half, size).slice(0, 3)];
}

/**
 * Where the drawing's labels go. The position names stay under their squares unless that
 * covers a name placed before (or a robot's); then they go beside or above their square,
 * on a side where they cover no other square either, which would make them read as that
 * one's name: on a pallet's grid drawn small the neighbours' names ran into one another.
 * The seen tags keep to their own position's square (its top
 * left corner, else another corner, else above it) and avoid the position names; the
 * hands' labels then go round their disc to the side where they cover no name, no tag and
 * the fewest squares: beside the pallet, "human-1: bottle-3" used to sit on the next
 * position's name. A hand's label with no such side is left out, as a name is: with twenty
 * people at the table their labels lay in a heap that none could be read in. Those of the
 * people at work go first (what they are doing is what a replay is watched for), then in
 * the order given, so the same frame always shows the same labels.
 */
export function layoutLabels(scene: LabelScene): LabelLayout {
  const { font, placeHalf: half } = scene;
  const places: Obstacle[] = scene.positions.map((p) => ({
    box: { x: p.at.x - half, y: p.at.y - half, width: 2 * half, height: 2 * half },
    weight: COVER_PLACE,
  }));
  const robotNames: Obstacle[] = scene.robots.map((r) => ({
    box: textBox(r.at.x, r.at.y + 75, textWidth(r.id.length, font), font, 'middle'),
    weight: COVER_TEXT,
  }));
  const names = new Map<string, Spot>();
  const text: Obstacle[] = [...robotNames];
  if (scene.names) {
    const size = font * NAME_EM;
    const spots = scene.positions.map((p) => nameSpots(p.at, half, scene.nameBaseline, size));
    const boxes = scene.positions.map((p, i) => spots[i].map((s) => textBox(s.x, s.y, textWidth(p.id.length, size), size, s.anchor)));
    // Under its own square a name covers what it always did; elsewhere a square is as bad as a name.
    const squares = boxes.map((cands) =>
      cands.map((b, i) => (i === 0 ? 0 : places.reduce((sum, o) => sum + overlapArea(b, o.box) * COVER_TEXT, 0))),
    );
    const choice = placeLabels(boxes, robotNames, scene.view, squares);
    scene.positions.forEach((p, i) => {
      const box = boxes[i][choice[i]];
      // Where even the best place runs into a name already there (a dense grid drawn
      // small), both would be unreadable: this one is left out, and the square's tooltip
      // gives it.
      if (text.some((o) => overlapArea(box, o.box) > HIDDEN_NAME_SHARE * box.width * box.height)) return;
      names.set(p.id, spots[i][choice[i]]);
      text.push({ box, weight: COVER_TEXT });
    });
  }

  const inset = half - 2;
  const tagCandidates = scene.seen.map((s) => {
    const { width, height } = tagSize(s.label, font);
    const c = s.at;
    return [
      { x: c.x - inset, y: c.y - inset, width, height },
      { x: c.x + inset - width, y: c.y - inset, width, height },
      { x: c.x - inset, y: c.y + inset - height, width, height },
      { x: c.x - width / 2, y: c.y - half - height - 2, width, height },
    ];
  });
  const tagChoice = placeLabels(tagCandidates, text, scene.view);
  const seen = new Map<string, { x: number; y: number }>();
  const tags: Obstacle[] = [];
  scene.seen.forEach((s, i) => {
    const b = tagCandidates[i][tagChoice[i]];
    seen.set(s.position, { x: b.x, y: b.y });
    tags.push({ box: b, weight: COVER_TEXT });
  });

  const size = font * HAND_EM;
  const discs: Obstacle[] = scene.hands.map((h) => ({
    box: { x: h.at.x - scene.handRadius, y: h.at.y - scene.handRadius, width: 2 * scene.handRadius, height: 2 * scene.handRadius },
    weight: COVER_PLACE,
  }));
  const spots = scene.hands.map((h) => spotsAround(h.at.x, h.at.y, scene.handRadius, size));
  // With a space's width of room at each end and some above and below: labels side by side
  // in a row of people, end to end but not overlapping, read as one ("human-13human-16"),
  // and so did a label whose line sat right under a name's ("pallet-4" over "human-1").
  const room = size * 0.3;
  const lead = size * 0.2;
  const handCandidates = scene.hands.map((h, i) =>
    spots[i].map((s) => {
      const box = textBox(s.x, s.y, textWidth(h.label.length, size), size, s.anchor);
      return { x: box.x - room, y: box.y - lead, width: box.width + 2 * room, height: box.height + 2 * lead };
    }),
  );
  const handOrder = scene.hands.map((_, i) => i);
  // Array.prototype.sort is stable: within each group, the order given.
  handOrder.sort((a, b) => Number(!scene.hands[a].active) - Number(!scene.hands[b].active));
  const handChoice = placeOrLeaveOut(handCandidates, [...places, ...discs], [...text, ...tags], scene.view, handOrder);
  const hands = new Map<string, Spot>();
  scene.hands.forEach((h, i) => {
    const c = handChoice[i];
    if (c !== null) hands.set(h.id, spots[i][c]);
  });
  return { names, seen, hands };
}
