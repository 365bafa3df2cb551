//! Fitting the view to the precedence graph without zooming out past where its boxes can be read.

export interface Box {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface Viewport {
  x: number;
  y: number;
  zoom: number;
}

export interface FitOptions {
  /** Room round the graph, as React Flow's numeric fitView padding: a share of the view. */
  padding: number;
  maxZoom: number;
  /** The least zoom a fit may choose; a graph that needs less is shown from its start. */
  readableZoom: number;
}

/** The box round all `boxes`, or null when there are none. */
export function boundsOf(boxes: Iterable<Box>): Box | null {
  let x0 = Infinity;
  let y0 = Infinity;
  let x1 = -Infinity;
  let y1 = -Infinity;
  for (const b of boxes) {
    x0 = Math.min(x0, b.x);
    y0 = Math.min(y0, b.y);
    x1 = Math.max(x1, b.x + b.width);
    y1 = Math.max(y1, b.y + b.height);
  }
  return Number.isFinite(x0) ? { x: x0, y: y0, width: x1 - x0, height: y1 - y0 } : null;
}

// React Flow's padding in pixels on each side (its parsePadding for a number), so that a
// graph that fits is framed exactly as React Flow's own fitView framed it before.
const sidePadding = (padding: number, size: number) => Math.floor((size - size / (1 + padding)) * 0.5);

/**
 * The viewport that shows `bounds` in a view of `width` by `height` pixels: the whole graph,
 * centred, when that takes no zoom below `readableZoom` (fitted whole, a chain of 40 boxes
 * shrank to 5% and its text to a pixel). A larger graph is shown at `readableZoom` from its
 * start, its left and top edges, where the layout puts the first operations; when `first`
 * (the model's first operation) is not in view so, as on a large graph whose separate parts
 * elk packs into a block, the view is centred on it instead, as far as the graph reaches.
 */
export function readableFit(bounds: Box, width: number, height: number, o: FitOptions, first?: Box): Viewport {
  const px = sidePadding(o.padding, width);
  const py = sidePadding(o.padding, height);
  const whole = Math.min((width - 2 * px) / bounds.width, (height - 2 * py) / bounds.height);
  const zoom = Math.min(Number.isFinite(whole) ? whole : o.maxZoom, o.maxZoom);
  if (zoom >= o.readableZoom) {
    return { x: width / 2 - (bounds.x + bounds.width / 2) * zoom, y: height / 2 - (bounds.y + bounds.height / 2) * zoom, zoom };
  }
  const z = o.readableZoom;
  // Each direction on its own: a long chain still fits top to bottom and stays centred so.
  const axis = (start: number, size: number, view: number, pad: number, f?: { at: number; size: number }) => {
    if (size * z + 2 * pad <= view) return view / 2 - (start + size / 2) * z;
    const fromStart = pad - start * z;
    if (!f || (f.at + f.size) * z + fromStart <= view - pad) return fromStart;
    const onFirst = view / 2 - (f.at + f.size / 2) * z;
    // Never past the graph's far end, where the view would show nothing.
    return Math.max(onFirst, view - pad - (start + size) * z);
  };
  return {
    x: axis(bounds.x, bounds.width, width, px, first && { at: first.x, size: first.width }),
    y: axis(bounds.y, bounds.height, height, py, first && { at: first.y, size: first.height }),
    zoom: z,
  };
}
