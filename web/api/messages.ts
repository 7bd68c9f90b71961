// The embedding API's public surface: every message a page that embeds Myomorph in an iframe may
// post to it, and every message the viewer posts back, declared once. A host page needs nothing
// else (this module has no DOM and no internals); embed-api.ts implements it, using these types
// for everything it reads and sends.
//
// Every message is an object with `myomorph: 1` (PROTOCOL) and a `type`. A command may carry an
// `id`; the viewer answers every command with exactly one reply, carrying the same `id`, sent to
// the sender's window and origin. Events carry no `id`: `ready` goes to the parent window once,
// `frame` to every window that has sent a command.

/** The protocol version: the `myomorph` field of every message, both ways. */
export const PROTOCOL = 1;

/** What a host may tag a command with; the reply carries it back unchanged. */
export type CommandId = string | number;

/**
 * Link parameters, by the names a link gives them (the README's "Links"), each a string as a
 * link writes it or a finite number.
 */
export type Params = Record<string, string | number>;

/**
 * Applies parameters with the same checks as a link; a value a link would ignore (malformed or
 * unknown) makes the whole command an `error` that changes nothing. Replied to with `state`, once
 * the frame it leads to has been drawn.
 */
export interface SetCommand {
  type: 'set';
  params: Params;
}

/** Starts playback. Replied to with `state`. */
export interface PlayCommand {
  type: 'play';
}

/** Stops playback. Replied to with `state`. */
export interface PauseCommand {
  type: 'pause';
}

/**
 * Shows frame `frame` (an integer from 0 to frames − 1) and pauses. Replied to with `state`, or
 * `error` for a frame out of range.
 */
export interface SeekCommand {
  type: 'seek';
  frame: number;
}

/** Asks for the state. Replied to with `state`, once the frame being drawn has been drawn. */
export interface GetStateCommand {
  type: 'getState';
}

/** Asks for a PNG of the frame as shown. Replied to with `snapshot`. */
export interface SnapshotCommand {
  type: 'snapshot';
}

/** Every command a host may send. Anything else carrying `myomorph: 1` is answered with `error`. */
export type Command = SetCommand | PlayCommand | PauseCommand | SeekCommand | GetStateCommand | SnapshotCommand;

/** A command as a host posts it. */
export type ToViewer = Command & { myomorph: typeof PROTOCOL; id?: CommandId };

/** One muscle at the shown frame, in SI units. */
export interface MuscleState {
  name: string;
  /** Metres. */
  length: number;
  /** Cubic metres. */
  volume: number;
  /** Newtons. */
  force: number;
}

/** The viewer's state, as a `state` reply describes the frame drawn. */
export interface ViewerState {
  /** Every link parameter, by its link name, as the string a link would carry. */
  params: Record<string, string>;
  frame: number;
  frames: number;
  playing: boolean;
  muscles: MuscleState[];
}

/** The reply to `set`, `play`, `pause`, `seek` and `getState`. */
export interface StateReply {
  type: 'state';
  state: ViewerState;
}

/** The reply to `snapshot`: the frame as shown, as a `data:image/png;base64,…` URL. */
export interface SnapshotReply {
  type: 'snapshot';
  dataUrl: string;
}

/** The reply to a command that could not be carried out; nothing was changed. */
export interface ErrorReply {
  type: 'error';
  /** What was wrong, in words. */
  message: string;
  /** The `type` of the command refused, as sent (empty when it had none). */
  command: string;
}

export type Reply = StateReply | SnapshotReply | ErrorReply;

/** Sent once, to the parent window, when the viewer has drawn its first frame. */
export interface ReadyEvent {
  type: 'ready';
}

/** Sent whenever the shown frame changes, to every window that has sent a command. */
export interface FrameEvent {
  type: 'frame';
  frame: number;
  frames: number;
}

export type ViewerEvent = ReadyEvent | FrameEvent;

/** A message as the viewer posts it: a reply (with its command's `id`, when that had one), or an event. */
export type FromViewer =
  | (Reply & { myomorph: typeof PROTOCOL; id?: CommandId })
  | (ViewerEvent & { myomorph: typeof PROTOCOL });
