// An Open MCT clock that ticks with the mission, not the wall: its value is the mission's UTC
// time from each `state` (so under time warp the conductor's window moves at the warp).

export const MISSION_CLOCK_KEY = 'drm1.mission';

export class MissionClock {
  constructor(mission) {
    this.key = MISSION_CLOCK_KEY;
    this.name = 'Mission clock';
    this.cssClass = 'icon-clock';
    this.description = 'Mission time from the DRM1 server (runs at its time warp)';
    this.mission = mission;
    this.listeners = new Map();
    this.lastTick = mission.nowUtcMs();
    mission.onState((state, utc) => this.tick(utc));
  }

  tick(utc) {
    this.lastTick = utc;
    for (const { fn, context } of this.listeners.get('tick') ?? []) fn.call(context, utc);
  }

  on(event, fn, context) {
    if (!this.listeners.has(event)) this.listeners.set(event, []);
    this.listeners.get(event).push({ fn, context });
    return this;
  }

  off(event, fn) {
    const list = this.listeners.get(event) ?? [];
    this.listeners.set(event, fn ? list.filter((l) => l.fn !== fn) : []);
    return this;
  }

  currentValue() {
    return this.lastTick;
  }
}
