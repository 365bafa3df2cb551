//! The studio's frame: header with file, validity, undo/redo and save; tabs; the current view.
import { useEffect, useState } from 'react';
import { summary } from './model/diagnostics';
import { useStudio } from './studio';
import { EditorView } from './graph/EditorView';
import { WorkcellView } from './cell/WorkcellView';
import { SimulationView } from './sim/SimulationView';
import { LiveView } from './live/LiveView';
import { FilesView } from './files/FilesView';
import { RunsView } from './runs/RunsView';
import { Dialog } from './ui/Dialog';

export type ViewName = 'editor' | 'workcell' | 'simulation' | 'live' | 'runs' | 'files';

const VIEWS: { name: ViewName; label: string; needsModel: boolean }[] = [
  { name: 'editor', label: 'Task editor', needsModel: true },
  { name: 'workcell', label: 'Workcell', needsModel: true },
  { name: 'simulation', label: 'Simulation', needsModel: true },
  { name: 'live', label: 'Live monitor', needsModel: false },
  { name: 'runs', label: 'Runs', needsModel: false },
  { name: 'files', label: 'Files', needsModel: false },
];

function viewFromHash(): ViewName {
  const name = window.location.hash.replace(/^#\/?/, '').split('?')[0];
  return (VIEWS.find((v) => v.name === name)?.name ?? 'editor') as ViewName;
}

/** Input types that hold typed text, which has its own undo. */
const TEXT_INPUTS = ['', 'text', 'search', 'email', 'url', 'tel', 'password', 'number'];

/**
 * Whether the shortcut came from a field being typed in: there Ctrl+Z undoes the typing. A
 * drop-down or a checkbox has no typing of its own to undo: its change is already an edit of
 * the model, which the shortcut undoes (leaving the drop-down first made every undo fail).
 */
function inTextField(target: EventTarget | null): boolean {
  const el = target as HTMLElement | null;
  if (!el || !el.tagName) return false;
  if (el.isContentEditable || el.tagName === 'TEXTAREA') return true;
  return el.tagName === 'INPUT' && TEXT_INPUTS.includes((el as HTMLInputElement).type);
}

export function App() {
  const s = useStudio();
  const [view, setView] = useState<ViewName>(viewFromHash);

  useEffect(() => {
    const onHash = () => setView(viewFromHash());
    window.addEventListener('hashchange', onHash);
    return () => window.removeEventListener('hashchange', onHash);
  }, []);

  const go = (v: ViewName) => {
    window.location.hash = `#/${v}`;
    setView(v);
  };

  // A monitor-only server (`flexteam simulate --realtime`) has no files: only the live view.
  const monitorOnly = s.workspace !== null && !s.workspace.has_files;
  const shown: ViewName = monitorOnly ? 'live' : !s.doc && VIEWS.find((v) => v.name === view)?.needsModel ? 'files' : view;

  useEffect(() => {
    const onKey = (e: KeyboardEvent) => {
      const mod = e.ctrlKey || e.metaKey;
      if (!mod) return;
      const key = e.key.toLowerCase();
      if (key === 's') {
        // Also from a field: leaving it takes what was typed, and the save waits for that
        // edit (left to the browser, Ctrl+S offered to save the web page).
        e.preventDefault();
        if (inTextField(e.target)) (e.target as HTMLElement).blur();
        void s.save();
        return;
      }
      if (inTextField(e.target)) return;
      if (key === 'z' && !e.shiftKey) {
        e.preventDefault();
        s.undo();
      } else if ((key === 'z' && e.shiftKey) || key === 'y') {
        e.preventDefault();
        s.redo();
      }
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [s]);

  return (
    <div className="app">
      <header className="topbar">
        <div className="brand">flexteam studio</div>
        {s.doc && (
          <div className="docinfo">
            <span className="filename" data-testid="file-name" title={s.path ?? 'untitled'}>
              {s.path ?? 'untitled'}
            </span>
            {s.dirty && (
              <span className="unsaved" data-testid="unsaved-marker" title="Unsaved changes">
                ● unsaved
              </span>
            )}
            <span
              className={`validity ${s.doc.valid ? 'ok' : 'bad'}`}
              data-testid="validity"
              data-valid={String(s.doc.valid)}
              title={summary(s.doc.diagnostics)}
            >
              {s.doc.valid ? '✓ valid' : '✗ invalid'} · {summary(s.doc.diagnostics)}
            </span>
          </div>
        )}
        {!monitorOnly && (
          <div className="actions">
            <button data-testid="undo" disabled={!s.canUndo} onClick={s.undo} title="Undo (Ctrl+Z)">
              ↶ Undo
            </button>
            <button data-testid="redo" disabled={!s.canRedo} onClick={s.redo} title="Redo (Ctrl+Shift+Z)">
              ↷ Redo
            </button>
            <button
              data-testid="save"
              // Prominent only when there is something to save.
              className={s.dirty ? 'primary' : undefined}
              disabled={!s.doc || !s.path}
              onClick={() => void s.save()}
              title={s.dirty ? 'Save (Ctrl+S)' : 'Save (Ctrl+S): nothing changed since the last save'}
            >
              Save
            </button>
          </div>
        )}
        <nav className="tabs" role="tablist">
          {VIEWS.filter((v) => !monitorOnly || v.name === 'live').map((v) => (
            <button
              key={v.name}
              role="tab"
              aria-selected={shown === v.name}
              className={shown === v.name ? 'tab active' : 'tab'}
              data-testid={`tab-${v.name}`}
              disabled={v.needsModel && !s.doc}
              onClick={() => go(v.name)}
            >
              {v.label}
            </button>
          ))}
        </nav>
      </header>
      {s.notice && (
        <div className={`notice ${s.notice.kind}`} data-testid="notice" role={s.notice.kind === 'error' ? 'alert' : 'status'}>
          <span>{s.notice.text}</span>
          <button className="link" onClick={() => s.notify(null)} aria-label="Dismiss">
            ✕
          </button>
        </div>
      )}
      <main className="main">
        {shown === 'editor' && <EditorView />}
        {shown === 'workcell' && <WorkcellView />}
        {shown === 'simulation' && <SimulationView onShowOp={() => go('editor')} />}
        {shown === 'live' && <LiveView />}
        {shown === 'runs' && <RunsView />}
        {shown === 'files' && <FilesView onOpened={() => go('editor')} />}
      </main>
      {s.confirm && (
        <Dialog
          title={s.confirm.title}
          confirmLabel={s.confirm.confirm}
          onCancel={() => s.ask(null)}
          onConfirm={() => {
            const c = s.confirm;
            s.ask(null);
            c?.onConfirm();
          }}
          alternative={
            s.confirm.alternative && {
              label: s.confirm.alternative.label,
              onChoose: () => {
                const c = s.confirm;
                s.ask(null);
                c?.alternative?.onChoose();
              },
            }
          }
        >
          {s.confirm.body}
        </Dialog>
      )}
    </div>
  );
}
