//! The typed client of the studio's JSON API and its live WebSocket.
import type {
  Document,
  FileVersion,
  DropsResponse,
  Edit,
  GoalStack,
  LiveCommand,
  LiveControlSent,
  LiveMessage,
  LiveRunInfo,
  RunDetail,
  RunInfo,
  Saved,
  SimRequest,
  SimResult,
  Workspace,
} from './types';

/** An error answer of the API (`{ error: { code, message } }`), or a failed request. */
export class ApiError extends Error {
  readonly code: string;
  readonly status: number;
  constructor(code: string, message: string, status: number) {
    super(message);
    this.name = 'ApiError';
    this.code = code;
    this.status = status;
  }
}

/** The token the page was opened with (`?token=...`), which every request must carry. */
export function pageToken(search: string = globalThis.location?.search ?? ''): string | null {
  const token = new URLSearchParams(search).get('token');
  return token && token.length > 0 ? token : null;
}

/** A workspace-relative path as a URL path: each segment escaped, the slashes kept. */
export function encodePath(path: string): string {
  return path
    .split('/')
    .map((segment) => encodeURIComponent(segment))
    .join('/');
}

export interface ClientOptions {
  /** Origin and prefix of the server; "" means the page's own origin. */
  base?: string;
  token?: string | null;
  fetch?: typeof fetch;
}

export class Client {
  private readonly base: string;
  private readonly token: string | null;
  private readonly fetchFn: typeof fetch;

  constructor(options: ClientOptions = {}) {
    this.base = options.base ?? '';
    this.token = options.token === undefined ? pageToken() : options.token;
    this.fetchFn = options.fetch ?? globalThis.fetch.bind(globalThis);
  }

  /** The URL of an API path, with the token as a query parameter when there is one. */
  url(path: string): string {
    if (!this.token) return `${this.base}${path}`;
    const sep = path.includes('?') ? '&' : '?';
    return `${this.base}${path}${sep}token=${encodeURIComponent(this.token)}`;
  }

  private async request<T>(method: string, path: string, body?: unknown): Promise<T> {
    const headers: Record<string, string> = { Accept: 'application/json' };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    if (this.token) headers.Authorization = `Bearer ${this.token}`;
    let response: Response;
    try {
      response = await this.fetchFn(this.url(path), {
        method,
        headers,
        body: body === undefined ? undefined : JSON.stringify(body),
      });
    } catch (e) {
      throw new ApiError('network', `the studio server cannot be reached: ${String(e)}`, 0);
    }
    const text = await response.text();
    let json: unknown = undefined;
    if (text.length > 0) {
      try {
        json = JSON.parse(text);
      } catch {
        json = undefined;
      }
    }
    if (!response.ok) {
      const err = (json as { error?: { code?: string; message?: string } } | undefined)?.error;
      throw new ApiError(
        err?.code ?? 'internal',
        err?.message ?? (text || `${response.status} ${response.statusText}`),
        response.status,
      );
    }
    if (json === undefined) {
      throw new ApiError('internal', `the server answered ${path} with something that is not JSON`, response.status);
    }
    return json as T;
  }

  workspace(): Promise<Workspace> {
    return this.request('GET', '/api/workspace');
  }
  open(path: string): Promise<Document> {
    return this.request('GET', `/api/files/${encodePath(path)}`);
  }
  /** The version of a file's text, without the check that a large model makes slow. */
  version(path: string): Promise<FileVersion> {
    return this.request('GET', `/api/versions/${encodePath(path)}`);
  }
  create(path: string, from: 'empty' | 'palletizing' | null): Promise<Document> {
    return this.request('POST', '/api/files', { path, from });
  }
  /** `baseVersion`: the version `text` was edited from, or null to replace whatever is on disk. */
  save(path: string, text: string, allowInvalid: boolean, baseVersion: string | null): Promise<Saved> {
    return this.request('PUT', `/api/files/${encodePath(path)}`, {
      text,
      allow_invalid: allowInvalid,
      base_version: baseVersion,
    });
  }
  analyze(text: string): Promise<Document> {
    return this.request('POST', '/api/analyze', { text });
  }
  edit(text: string, edits: Edit[]): Promise<Document> {
    return this.request('POST', '/api/edit', { text, edits });
  }
  derive(text: string, goal: GoalStack[]): Promise<{ edits: Edit[] }> {
    return this.request('POST', '/api/derive', { text, goal });
  }

  /** Where `object` may be dropped in `goal`: each position, with why the goal would then be refused. */
  drops(text: string, goal: GoalStack[], object: string): Promise<DropsResponse> {
    return this.request('POST', '/api/derive/drops', { text, goal, object });
  }
  simulate(req: SimRequest): Promise<SimResult> {
    return this.request('POST', '/api/simulate', req);
  }
  startLive(req: SimRequest, speed: number): Promise<{ id: string }> {
    return this.request('POST', '/api/live', { ...req, speed });
  }
  liveRuns(): Promise<LiveRunInfo[]> {
    return this.request('GET', '/api/live');
  }
  /** Pause, resume, stop or reload a real run; `file`: the workspace model to reload with. */
  controlLive(id: string, command: LiveCommand, file: string | null = null): Promise<LiveControlSent> {
    return this.request('POST', `/api/live/${encodeURIComponent(id)}/control`, { command, file });
  }
  /** The past runs of `flexteam run`, newest first. */
  runs(): Promise<RunInfo[]> {
    return this.request('GET', '/api/runs');
  }
  run(id: number): Promise<RunDetail> {
    return this.request('GET', `/api/runs/${encodeURIComponent(String(id))}`);
  }

  /** The WebSocket URL of a live run, on the page's origin unless a base was given. */
  liveSocketUrl(id: string): string {
    const path = this.url(`/api/live/${encodeURIComponent(id)}/ws`);
    if (/^https?:/.test(path)) return path.replace(/^http/, 'ws');
    const loc = globalThis.location;
    const proto = loc.protocol === 'https:' ? 'wss:' : 'ws:';
    return `${proto}//${loc.host}${path}`;
  }

  /** Follows a live run; returns a function that closes the socket. */
  follow(
    id: string,
    onMessage: (m: LiveMessage) => void,
    onClose: (reason: string | null) => void,
  ): () => void {
    const ws = new WebSocket(this.liveSocketUrl(id));
    let closedByUs = false;
    ws.onmessage = (ev) => {
      try {
        onMessage(JSON.parse(String(ev.data)) as LiveMessage);
      } catch (e) {
        onClose(`a live message could not be read: ${String(e)}`);
      }
    };
    ws.onerror = () => {
      if (!closedByUs) onClose('the live connection failed');
    };
    ws.onclose = (ev) => {
      if (!closedByUs) onClose(ev.code === 1000 || ev.code === 1005 ? null : `closed (${ev.code})`);
    };
    return () => {
      closedByUs = true;
      ws.close();
    };
  }
}

/** The client of the page: same origin, the page's token. */
export const api = new Client();
