//! The drawing of the precedence graph per opened document: node positions, whether elk has
//! laid it out, and the view. The task format has no place for a drawing, so it lives in the
//! browser while the page is open, and survives switching to another tab and back.
import type { Viewport } from '@xyflow/react';
import type { XY } from './layout';

export interface Drawing {
  positions: Map<string, XY>;
  /** elk's layout was asked for (once per opened document; later only on demand). */
  laidOut: boolean;
  /**
   * The operations the document was opened with have their first places (the quick
   * layout). Later ones go near the middle of the view: the first operation added to an
   * empty model went to the quick layout's first column, at the edge of the view.
   */
  placed: boolean;
  viewport: Viewport | null;
  /**
   * The view the last fit chose and the size of the graph's area in sight it was chosen for
   * (on a narrow screen the page scrolls, and part of the area can lie below the window's
   * edge). While the view is still that one, a change of that size (a window narrowed or snapped to half
   * the screen after the file was opened, a tablet turned, the panels settling) fits it
   * again; one the user has moved is left as it is.
   */
  fitted: { viewport: Viewport; width: number; height: number } | null;
}

let current: { loadId: number; drawing: Drawing } | null = null;

/** The drawing of one opened document (`loadId` counts the documents opened). */
export function drawingOf(loadId: number): Drawing {
  if (!current || current.loadId !== loadId) {
    current = { loadId, drawing: { positions: new Map(), laidOut: false, placed: false, viewport: null, fitted: null } };
  }
  return current.drawing;
}
