//! Small form controls: a text field that commits on Enter or leaving it, and the problem
//! messages shown under a field.
import { useEffect, useMemo, useState, type InputHTMLAttributes, type ReactElement } from 'react';
import type { DiagnosticView } from '../api/types';
import { studioHelp } from '../model/diagnostics';

/**
 * `onCommit` may answer whether the value was taken: when it resolves to false (refused,
 * and the notice says why), the field shows the value it had again, so that leaving it
 * later does not send the refused value once more.
 */
export function CommitInput(
  props: { value: string; onCommit: (v: string) => void | boolean | Promise<void | boolean> } & Omit<
    InputHTMLAttributes<HTMLInputElement>,
    'value' | 'onChange'
  >,
) {
  const { value, onCommit, ...rest } = props;
  const [text, setText] = useState(value);
  useEffect(() => setText(value), [value]);
  const commit = () => {
    if (text === value) return;
    const taken = onCommit(rest.inputMode === 'decimal' ? decimalPoint(text) : text);
    void Promise.resolve(taken).then((ok) => {
      if (ok === false) setText(value);
    });
  };
  return (
    <input
      {...rest}
      value={text}
      onChange={(e) => setText(e.target.value)}
      onBlur={commit}
      onKeyDown={(e) => {
        if (e.key === 'Enter') {
          e.preventDefault();
          commit();
        } else if (e.key === 'Escape') {
          setText(value);
        }
      }}
    />
  );
}

/** A number written with a decimal comma (`1,5`, as many countries write it) with a point. */
export function decimalPoint(text: string): string {
  return /^\s*[+-]?\d*,\d+\s*$/.test(text) ? text.replace(',', '.') : text;
}

/** The problems of one field (or element), under it. */
export function Problems({ list, testid = 'field-problem' }: { list: readonly DiagnosticView[]; testid?: string }) {
  if (list.length === 0) return null;
  return (
    <ul className="problems">
      {list.map((d, i) => {
        const help = studioHelp(d, true);
        return (
          <li key={i} className={d.severity} data-testid={testid} data-code={d.code}>
            <b>{d.code}</b> {d.message}
            {help && <div className="help">{help}</div>}
          </li>
        );
      })}
    </ul>
  );
}

/**
 * The `<option>`s of a drop-down of ids, rebuilt only when the ids change: on a large model
 * an edit re-renders the form, and a thousand fresh options would cost more than the edit.
 */
export function useIdOptions(ids: readonly string[]): ReactElement[] {
  const key = ids.join('\n');
  return useMemo(() => ids.map((id) => <option key={id} value={id}>{id}</option>), [key]);
}

/** A labelled whole-number field (team sizes, seeds); what is typed is kept within its range. */
export function CountField(props: {
  label: string;
  testid: string;
  value: number;
  onChange: (n: number) => void;
  max?: number;
  disabled?: boolean;
}) {
  const max = props.max ?? Number.MAX_SAFE_INTEGER;
  return (
    <label>
      {props.label}
      <input
        type="number"
        min={0}
        max={props.max}
        step={1}
        data-testid={props.testid}
        value={props.value}
        disabled={props.disabled}
        title={props.max === undefined ? 'a whole number, 0 or more' : `a whole number from 0 to ${props.max}`}
        onChange={(e) => {
          const n = Math.floor(Number(e.target.value));
          props.onChange(Number.isFinite(n) ? Math.min(max, Math.max(0, n)) : 0);
        }}
      />
    </label>
  );
}

/**
 * One problem of a list, its help too, as one target: a wrapped message was clickable on
 * its first line only. Without `onSelect` (a problem of the task as a whole) it is shown
 * but does nothing.
 */
/** `place`: the element it concerns, for a list of the whole model's problems. */
export function ProblemButton({
  diagnostic: d,
  onSelect,
  place,
}: {
  diagnostic: DiagnosticView;
  onSelect?: () => void;
  place?: string | null;
}) {
  const help = studioHelp(d);
  return (
    <button className="link problem" disabled={!onSelect} onClick={() => onSelect?.()} title={`line ${d.line}, column ${d.column}`}>
      <b>{d.code}</b> {place && <span className="problem-place">{place}:</span>} {d.message}
      {help && <span className="help">{help}</span>}
    </button>
  );
}
