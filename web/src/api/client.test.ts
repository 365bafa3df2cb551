//! Tests of the API client: URLs, the token, error answers.
import { describe, expect, it } from 'vitest';
import { ApiError, Client, encodePath, pageToken } from './client';

function fakeFetch(status: number, body: unknown, seen: { url: string; init: RequestInit }[]) {
  return (async (url: string, init: RequestInit) => {
    seen.push({ url, init });
    return new Response(typeof body === 'string' ? body : JSON.stringify(body), { status });
  }) as unknown as typeof fetch;
}

describe('api client', () => {
  it('reads the token from the page URL', () => {
    expect(pageToken('?token=abc&x=1')).toBe('abc');
    expect(pageToken('?x=1')).toBeNull();
    expect(pageToken('?token=')).toBeNull();
  });

  it('escapes path segments but keeps the slashes', () => {
    expect(encodePath('sub dir/a#b.xml')).toBe('sub%20dir/a%23b.xml');
  });

  it('passes the token on every request', async () => {
    const seen: { url: string; init: RequestInit }[] = [];
    const c = new Client({ token: 's3cret', fetch: fakeFetch(200, { files: [] }, seen) });
    await c.workspace();
    await c.edit('<task/>', [{ kind: 'remove_edge', from: 'a', to: 'b' }]);
    expect(seen[0].url).toBe('/api/workspace?token=s3cret');
    expect((seen[0].init.headers as Record<string, string>).Authorization).toBe('Bearer s3cret');
    expect(seen[1].init.method).toBe('POST');
    expect(JSON.parse(String(seen[1].init.body))).toEqual({
      text: '<task/>',
      edits: [{ kind: 'remove_edge', from: 'a', to: 'b' }],
    });
  });

  it('sends no token when the page has none', async () => {
    const seen: { url: string; init: RequestInit }[] = [];
    const c = new Client({ token: null, fetch: fakeFetch(200, {}, seen) });
    await c.open('models/a b.xml');
    expect(seen[0].url).toBe('/api/files/models/a%20b.xml');
    expect((seen[0].init.headers as Record<string, string>).Authorization).toBeUndefined();
  });

  it('turns error answers into ApiError with the code', async () => {
    const c = new Client({
      token: null,
      fetch: fakeFetch(422, { error: { code: 'invalid_model', message: 'the model has 2 errors' } }, []),
    });
    const err = await c.save('a.xml', 'x', false, null).catch((e: unknown) => e);
    expect(err).toBeInstanceOf(ApiError);
    expect((err as ApiError).code).toBe('invalid_model');
    expect((err as ApiError).status).toBe(422);
    expect((err as ApiError).message).toBe('the model has 2 errors');
  });

  it('reports a non-JSON error body as it is', async () => {
    const c = new Client({ token: null, fetch: fakeFetch(502, 'Bad Gateway', []) });
    const err = (await c.workspace().catch((e: unknown) => e)) as ApiError;
    expect(err.code).toBe('internal');
    expect(err.message).toBe('Bad Gateway');
  });

  it('builds the live socket URL on a given base', () => {
    const c = new Client({ base: 'http://127.0.0.1:9', token: 't', fetch: fakeFetch(200, {}, []) });
    expect(c.liveSocketUrl('r1')).toBe('ws://127.0.0.1:9/api/live/r1/ws?token=t');
  });
});
