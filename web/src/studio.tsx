//! The studio's shared state: the workspace, the open model's history, edits, saving, selection.
import { createContext, useCallback, useContext, useEffect, useMemo, useRef, useState, type ReactNode } from 'react';
import { api, ApiError } from './api/client';
import type { Document, Edit, Fault, SimResult, TargetKind, Workspace } from './api/types';
import { indexDiagnostics, summary, type DiagnosticIndex } from './model/diagnostics';
import * as H from './model/history';
import { followSelection } from './model/ids';

export interface Selection {
  kind: TargetKind;
  id: string;
  field?: string | null;
}

/**
 * `refused`: a change the server refused, cleared by the next change that is made; `reason`
 * says why, for a save that follows it. An `info` notice goes by itself after a while.
 */
export type Notice = { kind: 'error' | 'info'; text: string; refused?: boolean; reason?: string } | null;

/** How long an `info` notice stays; errors stay until dismissed or mended. */
const INFO_FOR_MS = 6000;

export interface Confirm {
  title: string;
  body: string;
  confirm: string;
  onConfirm: () => void;
  /** A third choice beside Cancel and the confirmation (Save, then go on). */
  alternative?: { label: string; onChoose: () => void };
}

export interface Studio {
  workspace: Workspace | null;
  refreshWorkspace: () => Promise<void>;
  doc: Document | null;
  path: string | null;
  diagnostics: DiagnosticIndex;
  dirty: boolean;
  canUndo: boolean;
  canRedo: boolean;
  /** Applies edits on the server; resolves false (and shows why) when they did not apply. */
  edit: (edits: Edit[]) => Promise<boolean>;
  undo: () => void;
  redo: () => void;
  /** Whether the file was written (not when it has errors: that is asked first). */
  save: () => Promise<boolean>;
  open: (path: string) => Promise<void>;
  create: (path: string, from: 'empty' | 'palletizing') => Promise<void>;
  selection: Selection | null;
  select: (s: Selection | null) => void;
  notice: Notice;
  notify: (n: Notice) => void;
  confirm: Confirm | null;
  ask: (c: Confirm | null) => void;
  /** The last simulation of this model, whose faults are shown on the operations. */
  sim: SimResult | null;
  /** The model text that simulation ran: another text means the model changed since. */
  simText: string | null;
  setSim: (r: SimResult | null, text?: string) => void;
  faultsByOp: ReadonlyMap<string, Fault[]>;
  /** Increases on every change of the document, for views that cache per document. */
  version: number;
  /** Increases whenever another document is opened (not on edits). */
  loadId: number;
}

const StudioContext = createContext<Studio | null>(null);

export function useStudio(): Studio {
  const s = useContext(StudioContext);
  if (!s) throw new Error('useStudio outside <StudioProvider>');
  return s;
}

function message(e: unknown): string {
  if (e instanceof ApiError) return e.message;
  return e instanceof Error ? e.message : String(e);
}

/** Keeps `?file=` (and any token) in the address bar, so a reload reopens the model. */
function rememberPath(path: string | null) {
  const url = new URL(window.location.href);
  if (path) url.searchParams.set('file', path);
  else url.searchParams.delete('file');
  window.history.replaceState(null, '', url.toString());
}

export function StudioProvider({ children }: { children: ReactNode }) {
  const [workspace, setWorkspace] = useState<Workspace | null>(null);
  const [history, setHistory] = useState<H.History<Document> | null>(null);
  const [path, setPath] = useState<string | null>(null);
  const [savedText, setSavedText] = useState<string | null>(null);
  const [selection, setSelection] = useState<Selection | null>(null);
  const [notice, setNotice] = useState<Notice>(null);
  const [confirm, setConfirm] = useState<Confirm | null>(null);
  const [simRun, setSimRun] = useState<{ result: SimResult; text: string | null } | null>(null);
  const sim = simRun?.result ?? null;
  const setSim = useCallback(
    (r: SimResult | null, text?: string) => setSimRun(r ? { result: r, text: text ?? null } : null),
    [],
  );
  const [version, setVersion] = useState(0);
  const [loadId, setLoadId] = useState(0);
  // Edits are applied one after another on the newest text, whatever the order of clicks.
  const queue = useRef<Promise<unknown>>(Promise.resolve());
  const latest = useRef<H.History<Document> | null>(null);
  const openPath = useRef<string | null>(null);
  // The version of the file on disk that the editor's text started from: a save based on
  // it is refused when another tab or program saved the file since (`changed_on_disk`).
  const diskVersion = useRef<string | null>(null);
  const savedTextNow = useRef<string | null>(null);
  const saving = useRef(false);
  latest.current = history;
  savedTextNow.current = savedText;

  const doc = history?.present ?? null;
  // Why the last change was refused, until one is made or the notice is dismissed: set
  // where the refusal happens, since a save that awaits it runs before the next render.
  const refusedNow = useRef<string | null>(null);
  const notify = useCallback((n: Notice) => {
    refusedNow.current = n?.refused ? (n.reason ?? n.text) : null;
    setNotice(n);
  }, []);
  useEffect(() => {
    if (notice?.kind !== 'info') return;
    const t = window.setTimeout(() => setNotice((n) => (n === notice ? null : n)), INFO_FOR_MS);
    return () => window.clearTimeout(t);
  }, [notice]);
  // The selection follows its element through a rename (and an undo of one); an element
  // gone from the model is no longer selected, so no form shows what is not there.
  const shownModel = useRef<Document['model']>(null);
  useEffect(() => {
    const model = doc?.model ?? null;
    const before = shownModel.current;
    shownModel.current = model;
    if (before !== model) setSelection((cur) => followSelection(cur, before, model));
  }, [doc]);
  const diagnostics = useMemo(() => indexDiagnostics(doc?.diagnostics ?? []), [doc]);

  const refreshWorkspace = useCallback(async () => {
    try {
      setWorkspace(await api.workspace());
    } catch (e) {
      setNotice({ kind: 'error', text: `The workspace cannot be listed: ${message(e)}` });
    }
  }, []);

  const load = useCallback((d: Document, p: string | null) => {
    openPath.current = p;
    diskVersion.current = d.version ?? null;
    setHistory(H.start(d));
    setPath(p);
    setSavedText(d.text);
    setSelection(null);
    setSim(null);
    setVersion((v) => v + 1);
    setLoadId((v) => v + 1);
    rememberPath(p);
  }, []);

  const open = useCallback(
    async (p: string) => {
      try {
        load(await api.open(p), p);
        setNotice(null);
      } catch (e) {
        setNotice({ kind: 'error', text: `${p} cannot be opened: ${message(e)}` });
      }
    },
    [load],
  );

  const create = useCallback(
    async (p: string, from: 'empty' | 'palletizing') => {
      try {
        const d = await api.create(p, from);
        load(d, d.path ?? p);
        setNotice({ kind: 'info', text: `${p} created.` });
        void refreshWorkspace();
      } catch (e) {
        setNotice({ kind: 'error', text: `${p} cannot be created: ${message(e)}` });
      }
    },
    [load, refreshWorkspace],
  );

  const edit = useCallback((edits: Edit[]): Promise<boolean> => {
    if (edits.length === 0) return Promise.resolve(true);
    const run = async (): Promise<boolean> => {
      const h = latest.current;
      if (!h) return false;
      try {
        const next = await api.edit(h.present.text, edits);
        const updated = H.push(h, next);
        latest.current = updated;
        setHistory(updated);
        setVersion((v) => v + 1);
        // Once a value is taken, the refusal of the one typed before no longer applies.
        refusedNow.current = null;
        setNotice((n) => (n?.refused ? null : n));
        return true;
      } catch (e) {
        refusedNow.current = message(e);
        setNotice({ kind: 'error', text: `That change could not be made: ${message(e)}`, refused: true, reason: message(e) });
        return false;
      }
    };
    const p = queue.current.then(run, run);
    queue.current = p;
    return p;
  }, []);

  /** Moves through the history (undo or redo); a step past either end changes nothing. */
  const step = useCallback((move: (h: H.History<Document>) => H.History<Document>) => {
    const h = latest.current;
    if (!h) return;
    const next = move(h);
    if (next === h) return;
    latest.current = next;
    setHistory(next);
    setVersion((v) => v + 1);
  }, []);
  const undo = useCallback(() => step(H.undo), [step]);
  const redo = useCallback(() => step(H.redo), [step]);

  const save = useCallback(async () => {
    // After the edits already asked for: a value typed and then saved at once is saved.
    await queue.current;
    const h = latest.current;
    if (!h || !path) return false;
    const text = h.present.text;
    const write = async (allowInvalid: boolean, overwrite = false): Promise<boolean> => {
      saving.current = true;
      try {
        const saved = await api.save(path, text, allowInvalid, overwrite ? null : diskVersion.current);
        diskVersion.current = saved.document.version ?? null;
        setSavedText(text);
        const cur = latest.current;
        // The server re-checked the same text; keep its analysis without an undo step.
        if (cur && cur.present.text === text) {
          const updated = H.replace(cur, saved.document);
          latest.current = updated;
          setHistory(updated);
        }
        const kept = saved.backup ? ` (previous version kept as ${saved.backup})` : '';
        // A change refused right before the save (a taken id typed and saved at once) is
        // not in the file: the notice must not say "Saved" alone, which hid the refusal.
        const refused = refusedNow.current;
        refusedNow.current = null;
        setNotice(
          refused
            ? { kind: 'error', text: `Saved ${saved.path}${kept}, without the last change, which could not be made: ${refused}` }
            : { kind: 'info', text: `Saved ${saved.path}${kept}.` },
        );
        void refreshWorkspace();
        return true;
      } catch (e) {
        if (e instanceof ApiError && e.code === 'invalid_model' && !allowInvalid) {
          askInvalid();
          return false;
        }
        if (e instanceof ApiError && e.code === 'changed_on_disk') {
          setConfirm({
            title: `${path} changed on disk`,
            body:
              `Since you opened ${path}, another tab or program saved it, so it no longer holds the version your edits start from. ` +
              'Overwrite it with what you see here (the version on disk is kept as its .bak), or reload it to see that version (your unsaved changes here are lost).',
            confirm: 'Overwrite',
            onConfirm: () => void write(allowInvalid, true),
            alternative: { label: 'Reload from disk', onChoose: () => void open(path) },
          });
          return false;
        }
        setNotice({ kind: 'error', text: `${path} was not saved: ${message(e)}` });
        return false;
      } finally {
        saving.current = false;
      }
    };
    const errors = h.present.diagnostics.filter((d) => d.severity === 'error');
    const askInvalid = () => {
      const first = errors[0];
      setConfirm({
        title: 'Save a model with errors?',
        body:
          `${path} has ${summary(errors)}` +
          (first ? ` (the first, line ${first.line}: ${first.message})` : '') +
          '. flexteam check and the robot will refuse the saved file until they are fixed.',
        confirm: 'Save with errors',
        onConfirm: () => void write(true),
      });
    };
    // Asked before the request when the model is known to have errors: a refused request
    // would first log a 422 in the browser's console. The server still refuses on its own.
    if (errors.length === 0) return write(false);
    askInvalid();
    return false;
  }, [path, refreshWorkspace, open]);

  // Coming back to the studio, the file may have been saved by another tab or program: an
  // unchanged model shows the new version at once, an edited one is told that a save will
  // ask before overwriting it. Nothing is checked while a save is under way (its own write
  // would look like another's).
  useEffect(() => {
    const check = async () => {
      const p = openPath.current;
      if (!p || saving.current || document.visibilityState !== 'visible') return;
      let onDisk: Document;
      try {
        // The version alone first: the whole document is checked again, slow on a large model.
        if ((await api.version(p)).version === diskVersion.current) return;
        onDisk = await api.open(p);
      } catch {
        return; // Gone or unreadable: saving says so, and writes it again.
      }
      const h = latest.current;
      if (p !== openPath.current || saving.current || !h || !onDisk.version) return;
      if (onDisk.version === diskVersion.current) return;
      if (onDisk.text === h.present.text) {
        diskVersion.current = onDisk.version;
        return;
      }
      const edited = savedTextNow.current !== null && h.present.text !== savedTextNow.current;
      if (edited) {
        setNotice({
          kind: 'error',
          text: `${p} was changed on disk by another tab or program. Saving will ask whether to overwrite that version or reload it.`,
        });
      } else {
        load(onDisk, p);
        setNotice({ kind: 'info', text: `${p} was changed on disk; this is the new version.` });
      }
    };
    const onVisible = () => void check();
    window.addEventListener('focus', onVisible);
    document.addEventListener('visibilitychange', onVisible);
    return () => {
      window.removeEventListener('focus', onVisible);
      document.removeEventListener('visibilitychange', onVisible);
    };
  }, [load]);

  useEffect(() => {
    void refreshWorkspace();
    const file = new URLSearchParams(window.location.search).get('file');
    if (file) void open(file);
  }, [refreshWorkspace, open]);

  // Back and Forward move between views only: the address keeps naming the open file
  // (going back past the opening of another file left the address naming the old one, so
  // a reload opened another file than the one shown). The path comes from a ref set when a
  // file is loaded, not from `path`: the Files view switches the view right after opening,
  // and that popstate came before the render with the new path.
  useEffect(() => {
    const keep = () => rememberPath(openPath.current);
    window.addEventListener('popstate', keep);
    return () => window.removeEventListener('popstate', keep);
  }, []);

  const dirty = doc !== null && savedText !== null && doc.text !== savedText;
  useEffect(() => {
    if (!dirty) return;
    const warn = (e: BeforeUnloadEvent) => {
      e.preventDefault();
    };
    window.addEventListener('beforeunload', warn);
    return () => window.removeEventListener('beforeunload', warn);
  }, [dirty]);

  const faultsByOp = useMemo(() => {
    const m = new Map<string, Fault[]>();
    for (const f of sim?.faults ?? []) {
      if (!f.op) continue;
      const l = m.get(f.op);
      if (l) l.push(f);
      else m.set(f.op, [f]);
    }
    return m;
  }, [sim]);

  const value: Studio = {
    workspace,
    refreshWorkspace,
    doc,
    path,
    diagnostics,
    dirty,
    canUndo: history ? H.canUndo(history) : false,
    canRedo: history ? H.canRedo(history) : false,
    edit,
    undo,
    redo,
    save,
    open,
    create,
    selection,
    select: setSelection,
    notice,
    notify,
    confirm,
    ask: setConfirm,
    sim,
    simText: simRun?.text ?? null,
    setSim,
    faultsByOp,
    version,
    loadId,
  };
  return <StudioContext.Provider value={value}>{children}</StudioContext.Provider>;
}
