// The reference C receiver of examples/firmware (test_fw_receiver_double),
// for the tests that talk to a device: MAGCAL_FW_RECEIVER, else the first
// build*/ folder of the repository that holds it (ctest -R firmware builds it).
import { existsSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = fileURLToPath(new URL('../../..', import.meta.url));

/** The C receiver's path, or null when it is not built. @returns {string | null} */
export function cReceiver() {
  if (process.env.MAGCAL_FW_RECEIVER) return process.env.MAGCAL_FW_RECEIVER;
  for (const d of readdirSync(repo).filter((n) => n.startsWith('build'))) {
    const p = join(repo, d, 'tests', 'test_fw_receiver_double');
    if (existsSync(p)) return p;
  }
  return null;
}
