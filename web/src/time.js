// Mission time as Open MCT counts it: UTC milliseconds. The server speaks MJD (`state.mjd`) and
// history seconds (seconds since the mission's start, `epoch_mjd`).

export const UNIX_EPOCH_MJD = 40587;
export const MS_PER_DAY = 86400000;

export function mjdToUtcMs(mjd) {
  return (mjd - UNIX_EPOCH_MJD) * MS_PER_DAY;
}

export function utcMsToMjd(ms) {
  return ms / MS_PER_DAY + UNIX_EPOCH_MJD;
}

export function historySecondsToUtcMs(seconds, epochMjd) {
  return mjdToUtcMs(epochMjd) + seconds * 1000;
}

export function utcMsToHistorySeconds(ms, epochMjd) {
  return (ms - mjdToUtcMs(epochMjd)) / 1000;
}
