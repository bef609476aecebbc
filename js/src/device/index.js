/**
 * `magcal/device`: writing a calibration to the firmware. The magcal line
 * protocol (docs/device-protocol.md) and MotionCal's packet, the exchange
 * with a device (ACK, NAK, read-back), and the C header export.
 * @module magcal/device
 */
export {
  PROTOCOL_VERSION, PROTOCOL_VERSION_CORRECTION, MAX_LINE, MAX_LINE_V2, ID_PATTERN, NAK_CODES, crc32, crc16, calibrationFields,
  calibrationId, frame, encodeSet, encodeGet, parseLine, checkReadBack, fallbackAfterNak, encodeMotionCal, decodeMotionCal,
} from './protocol.js';
export { LineQueue, sendCalibration, readCalibration } from './exchange.js';
export { calibrationHeaderFile } from './header.js';
