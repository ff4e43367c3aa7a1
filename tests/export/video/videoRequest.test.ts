import { describe, expect, it } from 'vitest';
import { cancelVideo, videoRequest, videoStatus } from '../../../src/export/video/videoRequest.ts';

describe('video requests by id', () => {
  it('rejects a bad id with a message naming the field', async () => {
    expect(await videoRequest({}, { id: '' })).toEqual({
      ok: false,
      error: 'id: expected a string of 1 to 100 characters',
    });
    expect(await videoRequest({}, { id: 'x'.repeat(101) })).toMatchObject({ ok: false });
  });

  it('has nothing to cancel or report for an unknown id', () => {
    expect(cancelVideo('never-started')).toBe(false);
    expect(videoStatus('never-started')).toBeUndefined();
  });

  it('an invalid document fails before an export is registered under its id', async () => {
    const result = await videoRequest({ settings: { fps: 0 } }, { id: 'bad-doc' });
    expect(result).toEqual({ ok: false, error: 'settings.fps: expected an integer ≥ 1' });
    expect(videoStatus('bad-doc')).toBeUndefined();
  });
});
