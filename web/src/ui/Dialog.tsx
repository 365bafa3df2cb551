//! A modal confirmation dialog (used for saving a model with errors, discarding changes).
import { useEffect, useRef, type ReactNode } from 'react';

export function Dialog(props: {
  title: string;
  children: ReactNode;
  confirmLabel: string;
  onConfirm: () => void;
  onCancel: () => void;
  alternative?: { label: string; onChoose: () => void };
}) {
  // Cancel has the focus: the dialogs confirm what cannot be taken back (a file saved with
  // errors, changes discarded), so Enter pressed by habit must not do it.
  const cancel = useRef<HTMLButtonElement>(null);
  useEffect(() => {
    cancel.current?.focus();
    const onKey = (e: KeyboardEvent) => {
      if (e.key === 'Escape') props.onCancel();
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [props]);
  return (
    <div className="dialog-backdrop" onPointerDown={props.onCancel}>
      <div
        className="dialog"
        role="dialog"
        aria-modal="true"
        aria-label={props.title}
        data-testid="dialog"
        onPointerDown={(e) => e.stopPropagation()}
      >
        <h2>{props.title}</h2>
        <div className="dialog-body">{props.children}</div>
        <div className="dialog-buttons">
          <button ref={cancel} data-testid="dialog-cancel" onClick={props.onCancel}>
            Cancel
          </button>
          {props.alternative && (
            <button data-testid="dialog-alternative" onClick={props.alternative.onChoose}>
              {props.alternative.label}
            </button>
          )}
          <button className="primary" data-testid="dialog-confirm" onClick={props.onConfirm}>
            {props.confirmLabel}
          </button>
        </div>
      </div>
    </div>
  );
}
