// The embedding API's public surface: every message a page that embeds Myomorph in an iframe may
// post to it, and every message the viewer posts back, declared once. A host page needs nothing
// else (this module has no DOM and no internals); embed-api.ts implements it, using these types
// for everything it reads and sends.
//
// Every message is an object with `myomorph: 1` (PROTOCOL) and a `type`. A command may carry an
// `id`; the viewer answers every command with exactly one reply, carrying the same `id`, sent to
// the sender's window and origin. Events carry no `id`: `ready` goes to the parent window once,
// `frame` and `select` to every window that has sent a command.
//
// Parts (muscles, bones, the surfaces of an uploaded mesh) are named as the model names them:
// `getState` lists them in `parts`. A command naming a part the model shown lacks is an `error`
// that changes nothing.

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

/**
 * Selects the part named `part` (tinted in the view, named on the card, its readouts row
 * marked), or clears the selection with null. Replied to with `state`, or `error` for a part the
 * model lacks. A host selecting sends no `select` event; a user picking does.
 */
export interface SelectCommand {
  type: 'select';
  part: string | null;
}

/**
 * Hides the parts named (they are not drawn, and cannot be picked); a selected part among them
 * is no longer selected. Replied to with `state`, or `error` when any name is unknown.
 */
export interface HideCommand {
  type: 'hide';
  parts: string[];
}

/**
 * Shows the parts named again. While a part is isolated, the others stay hidden, now by name.
 * Replied to with `state`, or `error` when any name is unknown.
 */
export interface ShowCommand {
  type: 'show';
  parts: string[];
}

/** Shows (`on: true`) or hides every visible muscle's name over the view. Replied to with `state`. */
export interface LabelsCommand {
  type: 'labels';
  on: boolean;
}

/** Asks for a PNG of the frame as shown. Replied to with `snapshot`. */
export interface SnapshotCommand {
  type: 'snapshot';
}

/** Every command a host may send. Anything else carrying `myomorph: 1` is answered with `error`. */
export type Command =
  | SetCommand
  | PlayCommand
  | PauseCommand
  | SeekCommand
  | SelectCommand
  | HideCommand
  | ShowCommand
  | LabelsCommand
  | GetStateCommand
  | SnapshotCommand;

/** A command as a host posts it. */
export type ToViewer = Command & { myomorph: typeof PROTOCOL; id?: CommandId };

/**
 * One muscle at the shown frame, in SI units but for angles (degrees) and what is normalised to
 * the muscle's optimal fibre length l0.
 */
export interface MuscleState {
  name: string;
  /** The musculotendon length, origin to insertion with the tendons (metres). */
  length: number;
  /** What the muscle's bellies enclose together (cubic metres). */
  volume: number;
  /** Fibre length over optimal fibre length. */
  fibre_length: number;
  /** The angle between the fibres and the tendon (degrees). */
  pennation: number;
  /** Fibre velocity in optimal fibre lengths per second, negative while shortening; 0 with `duration=0`. */
  velocity: number;
  /** The fibres' active force along the tendon (newtons). */
  active_force: number;
  /** The fibres' passive force along the tendon (newtons). */
  passive_force: number;
  /** Active and passive together (newtons). */
  force: number;
  /** −dL/dθ about the hinge (metres), positive for a muscle that flexes it; null for a model without one. */
  moment_arm: number | null;
}

/** A joint of the model at the shown frame: the elbow of the `arm` preset. */
export interface JointState {
  /** The model's name for it (`elbow`). */
  name: string;
  /** Its angle in degrees, 0 with the arm straight, growing as it flexes. */
  angle: number;
}

/** One part of the model shown. */
export interface PartState {
  /** The model's name for it, as commands and links name it. */
  name: string;
  /** `surface`: an open mesh of an uploaded file. */
  kind: 'muscle' | 'bone' | 'surface';
}

/** The viewer's state, as a `state` reply describes the frame drawn. */
export interface ViewerState {
  /** Every link parameter, by its link name, as the string a link would carry. */
  params: Record<string, string>;
  frame: number;
  frames: number;
  playing: boolean;
  muscles: MuscleState[];
  /** The model's joints; empty for a model without one. */
  joints: JointState[];
  /** The selected part's name, or null. */
  selection: string | null;
  /** The names of the parts not drawn: those hidden, and with a part isolated every other. */
  hidden: string[];
  /** Whether muscle names are shown over the view. */
  labels: boolean;
  /** Every part of the model, muscles first (in model order), then bones, then surfaces. */
  parts: PartState[];
}

/** The reply to `set`, `play`, `pause`, `seek`, `select`, `hide`, `show`, `labels` and `getState`. */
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

/**
 * Sent whenever the shown frame changes, to every window that has sent a command, with the
 * muscles and joints of that frame as `getState` gives them.
 */
export interface FrameEvent {
  type: 'frame';
  frame: number;
  frames: number;
  muscles: MuscleState[];
  joints: JointState[];
}

/**
 * Sent when the user selects a part by tapping the view or from the keyboard (`part` its name),
 * or clears the selection (null), to every window that has sent a command.
 */
export interface SelectEvent {
  type: 'select';
  part: string | null;
}

export type ViewerEvent = ReadyEvent | FrameEvent | SelectEvent;

/** A message as the viewer posts it: a reply (with its command's `id`, when that had one), or an event. */
export type FromViewer =
  | (Reply & { myomorph: typeof PROTOCOL; id?: CommandId })
  | (ViewerEvent & { myomorph: typeof PROTOCOL });
