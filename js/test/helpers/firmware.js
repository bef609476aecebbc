// The reference C receiver of examples/firmware (test_fw_receiver_double),
// for the tests that talk to a device: MAGCAL_FW_RECEIVER, else the first
// build*/ folder of the repository that holds it (ctest -R firmware builds it).
import { existsSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = fileURLToPath(new URL('../../..', import.meta.url));

/**
 * The C receiver's path, or null when it is not built. `protocol` 1: the
 * version-1 build (test_fw_receiver_double_v1, beside the other).
 * @param {1 | 2} [protocol] @returns {string | null}
 */
export function cReceiver(protocol = 2) {
  const name = protocol === 1 ? 'test_fw_receiver_double_v1' : 'test_fw_receiver_double';
  if (process.env.MAGCAL_FW_RECEIVER) {
    const p = protocol === 1 ? `${process.env.MAGCAL_FW_RECEIVER}_v1` : process.env.MAGCAL_FW_RECEIVER;
    return existsSync(p) ? p : null;
  }
  for (const d of readdirSync(repo).filter((n) => n.startsWith('build'))) {
    const p = join(repo, d, 'tests', name);
    if (existsSync(p)) return p;
  }
  return null;
}
