// A course page driving an embedded Myomorph viewer. `window.myomorph` is what this page (and
// the browser tests) use: send(command) resolves with the viewer's one reply to it, and
// lesson(frame) runs the lesson: select a muscle, play, pause at a frame. The messages both ways
// are declared, with their fields, in web/api/messages.ts.

/** @typedef {import('../../web/api/messages').Command} Command */
/** @typedef {import('../../web/api/messages').FromViewer} FromViewer */

const viewerUrl =
  new URLSearchParams(location.search).get('viewer') ??
  new URL('../../courses/anatomy/myomorph/?v=1&embed=1&preset=arm&ui=readouts', location.href).href;
const frame = document.getElementById('viewer');
frame.src = viewerUrl;
const viewerOrigin = new URL(viewerUrl, location.href).origin;

const pending = new Map();
const events = [];
let nextId = 1;
let readyResolve;
const ready = new Promise((resolve) => (readyResolve = resolve));

function log(direction, message) {
  const item = document.createElement('li');
  item.textContent = `${direction} ${JSON.stringify(message).slice(0, 300)}`;
  document.getElementById('host-log').prepend(item);
}

window.addEventListener('message', (event) => {
  if (event.source !== frame.contentWindow || event.origin !== viewerOrigin) return;
  const message = event.data;
  if (!message || message.myomorph !== 1) return;
  log('←', message);
  if (message.id !== undefined && pending.has(message.id)) {
    pending.get(message.id)(message);
    pending.delete(message.id);
    return;
  }
  events.push(message);
  if (message.type === 'ready') readyResolve(message);
  if (message.type === 'frame') {
    document.getElementById('host-frame').value = message.frame;
    showReadout(message);
    for (const waiter of frameWaiters.splice(0)) waiter(message.frame);
  }
  if (message.type === 'select') {
    document.getElementById('host-selected').textContent = message.part ? `The student selected ${message.part}.` : 'Nothing selected.';
  }
});

/** Those waiting for the next `frame` event. */
const frameWaiters = [];

/** Resolves with the next frame the viewer shows. */
function nextFrame() {
  return new Promise((resolve) => frameWaiters.push(resolve));
}

/**
 * Sends a command and resolves with its reply.
 * @param {Command} command
 * @returns {Promise<FromViewer>}
 */
function send(command) {
  const id = nextId++;
  const message = { myomorph: 1, id, ...command };
  log('→', message);
  return new Promise((resolve) => {
    pending.set(id, resolve);
    frame.contentWindow.postMessage(message, viewerOrigin);
  });
}

/** Sends anything at all, for testing how the viewer answers malformed messages. */
function sendRaw(message) {
  frame.contentWindow.postMessage(message, viewerOrigin);
}

/** Writes a frame's joints and muscles, from a `state` reply's state or a `frame` event. */
function showReadout({ frame, frames, muscles, joints }) {
  const angles = joints.map((j) => `${j.name} ${j.angle.toFixed(0)}°`);
  const forces = muscles.map((m) => `${m.name} ${(m.length * 100).toFixed(1)} cm, l/l0 ${m.fibre_length.toFixed(2)}, ${m.force.toFixed(0)} N`);
  document.getElementById('host-readout').textContent = `Frame ${frame + 1}/${frames}: ${[...angles, ...forces].join(' · ')}`;
}

function showState(reply) {
  if (reply.type === 'state') showReadout(reply.state);
}

document.getElementById('host-play').addEventListener('click', () => send({ type: 'play' }).then(showState));
document.getElementById('host-pause').addEventListener('click', () => send({ type: 'pause' }).then(showState));
document.getElementById('host-seek').addEventListener('click', () =>
  send({ type: 'seek', frame: Number(document.getElementById('host-frame').value) }).then(showState),
);
document.getElementById('host-contract').addEventListener('click', () =>
  send({ type: 'set', params: { degree: 1, frame: 29 } }).then(showState),
);
/**
 * The lesson: the long head of biceps selected and every muscle named, the contraction played
 * from the start, and paused on `frame` once playback has reached it (seeking there shows
 * exactly that frame, whatever frame playback had moved on to).
 * @param {number} frame
 * @returns {Promise<FromViewer>} the viewer's state at that frame
 */
async function lesson(frame) {
  await send({ type: 'select', part: 'BIClong' });
  await send({ type: 'labels', on: true });
  await send({ type: 'seek', frame: 0 });
  const playing = await send({ type: 'play' });
  const target = Math.min(frame, playing.state.frames - 1);
  while ((await nextFrame()) < target);
  const paused = await send({ type: 'seek', frame: target });
  showState(paused);
  return paused;
}

const BONES = ['humerus', 'ulna', 'radius'];
document.getElementById('host-lesson').addEventListener('click', () => lesson(Number(document.getElementById('host-lesson-frame').value)));
document.getElementById('host-hide-bones').addEventListener('click', () => send({ type: 'hide', parts: BONES }).then(showState));
document.getElementById('host-show-bones').addEventListener('click', () => send({ type: 'show', parts: BONES }).then(showState));
document.getElementById('host-snapshot').addEventListener('click', async () => {
  const reply = await send({ type: 'snapshot' });
  const image = document.getElementById('host-image');
  image.src = reply.dataUrl;
  image.hidden = false;
});

window.myomorph = { send, sendRaw, ready, events, lesson };
