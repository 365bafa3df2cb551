//! The files of the workspace: open a model, create a new one (empty or the palletizing example).
import { useState } from 'react';
import { useStudio } from '../studio';
import { modelPath } from './paths';

function when(ms: number): string {
  if (!ms) return '';
  return new Date(ms).toLocaleString();
}

export function FilesView({ onOpened }: { onOpened: () => void }) {
  const s = useStudio();
  const [name, setName] = useState('');
  const [from, setFrom] = useState<'empty' | 'palletizing'>('empty');
  const files = s.workspace?.files ?? [];

  const guard = (action: () => void) => {
    if (!s.dirty) return action();
    s.ask({
      title: 'Discard unsaved changes?',
      body: `${s.path ?? 'The open model'} has changes that are not saved.`,
      confirm: 'Discard them',
      onConfirm: action,
      // Offered when saving needs no second question (a model with errors asks one).
      alternative: s.doc?.valid
        ? {
            label: 'Save, then go on',
            onChoose: () => {
              void s.save().then((saved) => saved && action());
            },
          }
        : undefined,
    });
  };

  const openFile = (path: string) =>
    guard(() => {
      void s.open(path).then(onOpened);
    });

  const create = () => {
    const path = modelPath(name);
    if (!path) {
      s.notify({ kind: 'error', text: 'Give the new model a file name, e.g. my-task.xml.' });
      return;
    }
    guard(() => {
      void s.create(path, from).then(() => {
        setName('');
        onOpened();
      });
    });
  };

  return (
    <div className="files" data-testid="files">
      <section>
        <h2>Workspace {s.workspace ? <code>{s.workspace.name}</code> : null}</h2>
        {files.length === 0 && <p className="muted">No task models here yet: create one below.</p>}
        <ul className="file-list" data-testid="file-list">
          {files.map((f) => (
            <li key={f.path} className={`file ${f.kind}${f.path === s.path ? ' open' : ''}`} data-testid="file-item" data-path={f.path}>
              {f.kind === 'model' ? (
                <button className="link" data-testid="file-open" onClick={() => openFile(f.path)}>
                  {f.path}
                </button>
              ) : (
                <span>{f.path}</span>
              )}
              <span className="muted">
                {f.kind} · {(f.size / 1024).toFixed(1)} KiB · {when(f.modified_ms)}
              </span>
            </li>
          ))}
        </ul>
        <button onClick={() => void s.refreshWorkspace()} data-testid="files-refresh">
          ↻ Refresh
        </button>
      </section>
      <section>
        <h2>New task model</h2>
        <form
          className="inline-form"
          onSubmit={(e) => {
            e.preventDefault();
            create();
          }}
        >
          <label>
            file name
            <input data-testid="new-file-name" placeholder="my-task.xml" value={name} onChange={(e) => setName(e.target.value)} />
          </label>
          <label>
            start from
            <select data-testid="new-file-from" value={from} onChange={(e) => setFrom(e.target.value as 'empty' | 'palletizing')}>
              <option value="empty">an empty model (one robot)</option>
              <option value="palletizing">the palletizing example</option>
            </select>
          </label>
          <button className="primary" type="submit" data-testid="new-file-create">
            Create
          </button>
        </form>
      </section>
    </div>
  );
}
