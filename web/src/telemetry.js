// Telemetry for Open MCT: real time from the `state` stream of the one `/ws` session, history
// from `GET /history` (history seconds converted to and from the conductor's UTC).

import { TYPES } from './ids.js';
import { fieldValue } from './record.js';
import { historySecondsToUtcMs, utcMsToHistorySeconds } from './time.js';

/// What each telemetry point delivered, for the page's own checks (window.drm1.stats).
export class TelemetryStats {
  constructor() {
    this.realtime = new Map();  // "vessel field" -> {count, first, last, min}
    this.requests = [];  // {vessel, field, start, end, count}
  }

  countRealtime(vessel, field, datum) {
    const key = `${vessel} ${field}`;
    const s = this.realtime.get(key) ?? { count: 0, first: datum, last: datum, min: datum.value, subscribers: 0 };
    s.count += 1;
    s.last = datum;
    s.min = Math.min(s.min, datum.value);
    this.realtime.set(key, s);
  }

  realtimeOf(vessel, field) {
    return this.realtime.get(`${vessel} ${field}`);
  }
}

export function telemetryDatum(record, field, utc) {
  const value = fieldValue(record, field);
  return typeof value === 'number' ? { utc, value } : undefined;
}

export class Drm1TelemetryProvider {
  constructor(mission, stats = new TelemetryStats()) {
    this.mission = mission;
    this.stats = stats;
  }

  supportsRequest(domainObject) {
    return domainObject.type === TYPES.telemetry;
  }

  supportsSubscribe(domainObject) {
    return domainObject.type === TYPES.telemetry;
  }

  async request(domainObject, options = {}) {
    const { vessel, field } = domainObject.drm1;
    const epoch = this.mission.epochMjd;
    if (epoch === null) return [];
    const start = Math.max(0, utcMsToHistorySeconds(options.start ?? 0, epoch));
    const end = utcMsToHistorySeconds(options.end ?? this.mission.nowUtcMs(), epoch);
    if (!(end >= start)) return [];
    const samples = await this.mission.history(vessel, field, start, end);
    let data = samples.map((s) => ({ utc: historySecondsToUtcMs(s.t, epoch), value: s.value }));
    if (options.strategy === 'latest' || options.size === 1) data = data.slice(-1);
    this.stats.requests.push({ vessel, field, start, end, count: data.length });
    return data;
  }

  subscribe(domainObject, callback) {
    const { vessel, field } = domainObject.drm1;
    return this.mission.onState((state, utc) => {
      const record = state.vessels?.find((v) => v.name === vessel);
      const datum = record && telemetryDatum(record, field, utc);
      if (!datum) return;
      this.stats.countRealtime(vessel, field, datum);
      callback(datum);
    });
  }
}
