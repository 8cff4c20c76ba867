// Small DOM helpers for the plugin's views, and the one shape every view provider has.

/// An element with attributes (`class`, `data-*`, event handlers as `onclick`) and children.
export function h(tag, attributes = {}, ...children) {
  const svg = ['svg', 'g', 'polyline', 'circle', 'rect', 'line', 'text', 'path', 'title'].includes(tag);
  const el = svg ? document.createElementNS('http://www.w3.org/2000/svg', tag) : document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) {
    if (value === undefined || value === null || value === false) continue;
    if (name.startsWith('on')) el.addEventListener(name.slice(2), value);
    else el.setAttribute(name, value === true ? '' : String(value));
  }
  for (const child of children.flat()) {
    if (child === undefined || child === null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return el;
}

/// An Open MCT view provider for the given types. `create(domainObject, element, openmct)`
/// builds the view in `element` and returns a function that tears it down.
export function viewProvider(openmct, { key, name, cssClass, types, priority = 1, create }) {
  return {
    key,
    name,
    cssClass,
    canView(domainObject) {
      return types.includes(domainObject.type);
    },
    view(domainObject) {
      let teardown = () => {};
      return {
        show(element) {
          element.classList.add('drm1-view');
          teardown = create(domainObject, element, openmct) ?? (() => {});
        },
        destroy() {
          teardown();
        }
      };
    },
    priority(domainObject) {
      return types[0] === domainObject.type ? priority + 100 : priority;
    }
  };
}

/// Calls `fn` now and then every `ms` until the returned function is called; the next call
/// waits for the previous one to settle, so a slow answer never piles up requests.
export function repeat(fn, ms) {
  let stopped = false;
  let timer = null;
  const run = async () => {
    try {
      await fn();
    } catch (e) {
      console.warn('drm1:', e);
    }
    if (!stopped) timer = setTimeout(run, ms);
  };
  run();
  return () => {
    stopped = true;
    clearTimeout(timer);
  };
}

export function formatNumber(value, digits = 1) {
  return typeof value === 'number' ? value.toLocaleString('en-US', { maximumFractionDigits: digits }) : String(value ?? '');
}
