// The live check offers the roll correction (issue 27): the card against
// an encoder shows a deviation, the page fits the correction through the
// package (the core's fit), shows the card before and after, and the
// calibration carries it: the live roll, the JSON (schema version 2) and the
// saved session. Then the page's Send to device carries it to the reference
// C receiver (examples/firmware, built by CMake) behind the mock port
// (device-relay.mjs): a version-2 receiver stores it and reads it back bit
// for bit; a version-1 one answers NAK,VERSION and the page sends it again
// in version 1, saying the correction stays on the host.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, OUT, reloadAndRestore } from './helpers.mjs';
import { liveCheckedPage, axe } from './live-helpers.mjs';
import { calibrationFromJSON } from '../../js/src/index.node.js';
import * as dev from '../../js/src/device/index.js';
import { cReceiver } from '../../js/test/helpers/firmware.js';
import { relayDevice } from './device-relay.mjs';

let env;
before(async () => {
  env = await launch();
});
after(async () => {
  await env?.close();
});

const rad = Math.PI / 180;
/** An encoder that reads 1.2 sin 2r + 0.7 cos r degrees off (r the true roll). */
const deviation = (r) => 1.2 * Math.sin(2 * r * rad) + 0.7 * Math.cos(r * rad);

test('a deviation on the live card: the core\'s correction fitted, the card before and after, and the calibration carries it (JSON v2, saved)', { timeout: 180_000 }, async () => {
  const { page, context, errors, m, live } = await liveCheckedPage(env, { deviation });
  try {
    await page.waitForSelector('#live-correct:not([hidden])');
    const cal = await page.evaluate(() => { const c = window.magcalApp.session.calibration; return { K: c.K, b: c.b, azimuthOffset: c.azimuthOffset, correction: c.correction ?? null }; });
    assert.equal(cal.correction, null);
    // The same fit in Node through the package (the core's, as magcal verify --fit-correction).
    const enc = Float64Array.from(live.trueRollDeg, (r) => r + 12.5 + deviation(r));
    const want = m.verify(cal, { x: live.x, y: live.y }, enc, { headingDeg: 90, bins: 12, fitCorrection: true });
    assert.ok(want.correction.fitted, want.correction.reason);
    await page.click('#live-correct');
    await page.waitForSelector('#live-correction-summary', { timeout: 30_000 });
    const got = await page.evaluate(() => Object.fromEntries(Object.entries(document.querySelector('#live-correction-summary').dataset).map(([k, v]) => [k, Number(v)])));
    assert.equal(got.order, want.correction.order);
    assert.ok(Math.abs(got.beforeRms - want.overall.rmsDeg) < 1e-12, `before ${got.beforeRms} vs ${want.overall.rmsDeg}`);
    assert.ok(Math.abs(got.afterRms - want.correction.overall.rmsDeg) < 1e-12, `after ${got.afterRms} vs ${want.correction.overall.rmsDeg}`);
    assert.ok(got.beforeRms > 0.5 && got.afterRms < got.beforeRms / 4, `the correction removes the deviation: RMS ${got.beforeRms} -> ${got.afterRms} deg`);
    console.log(`# correction of order ${got.order}: live RMS ${got.beforeRms.toFixed(3)} -> ${got.afterRms.toFixed(3)} deg`);
    assert.equal(await page.locator('#live-correction table').count(), 2, 'the card before and after');
    assert.match(await page.textContent('#live-status'), /^Correction of order \d applied: the calibration carries it .* the page says the correction stays here\)\.$/);
    assert.equal(await page.isHidden('#live-correct'), true, 'offered once per calibration');

    // The calibration carries it: the package's own mapping of the fit, the JSON v2, the card recomputed with it.
    const terms = [...want.correction.terms].sort((a, b) => a.k - b.k);
    const carried = await page.evaluate(() => window.magcalApp.session.calibration.correction);
    assert.deepEqual(carried, { order: want.correction.order, constantDeg: want.correction.constantDeg, sinDeg: terms.map((t) => t.sinDeg), cosDeg: terms.map((t) => t.cosDeg) });
    const json = JSON.parse(await page.textContent('#export-json'));
    assert.equal(json.version, 2);
    assert.equal(json.correction.order, want.correction.order);
    const back = calibrationFromJSON(JSON.stringify(json));
    assert.deepEqual(back.correction, carried, 'the JSON reads back to the same correction');
    const after = m.verify(back, { x: live.x, y: live.y }, enc, { headingDeg: 90, bins: 12 });
    await page.waitForFunction((r) => Math.abs(Number(document.querySelector('#live-card').dataset.rms) - r) < 1e-9, after.overall.rmsDeg, { timeout: 10_000 });
    assert.ok(after.overall.rmsDeg < got.beforeRms / 4, `the corrected calibration's card: RMS ${after.overall.rmsDeg}`);
    assert.equal(await page.evaluate(() => window.magcalApp.session.calibrationCurrent), true);
    await page.locator('#live-panel').screenshot({ path: `${OUT}45-live-correction.png` });
    assert.deepEqual(await axe(page), [], 'axe-core with the correction shown');

    // Saved with the session: after a reload and Restore the calibration still carries it.
    await page.click('#live-stop');
    await reloadAndRestore(page);
    assert.deepEqual(await page.evaluate(() => window.magcalApp.session.calibration?.correction), carried);

    // Send to device: the C receiver behind the port, version 2 and then a version-1 build.
    const receivers = { 2: cReceiver(2), 1: cReceiver(1) };
    if (!receivers[2] || !receivers[1]) {
      console.log('# the C receivers are not built (cmake --build build --target test_fw_receiver_double test_fw_receiver_double_v1): Send to them skipped');
    } else {
      const relay = await relayDevice(page);
      try {
        for (const protocol of /** @type {const} */ ([2, 1])) {
          await relay.attach(receivers[protocol]);
          await page.evaluate(() => { const d = window.__serialMock.device; d.written.length = 0; d.replies.length = 0; });
          const id = `rig-v${protocol}`;
          await page.click('#send-open');
          await page.waitForSelector('#send-dialog[open]');
          await page.fill('#send-id', id);
          const set = dev.encodeSet(back, { id });
          assert.equal(set.version, 2, 'a calibration with a correction goes out in protocol version 2');
          assert.equal(await page.textContent('#send-packet'), set.line, 'the dialog shows the version-2 packet the package encodes');
          await page.click('#send-go');
          await page.waitForSelector('#send-dialog[data-outcome="ok"]', { timeout: 20_000 });
          const result = await page.textContent('#send-result');
          const seen = await page.evaluate(() => ({ written: window.__serialMock.device.written, replies: window.__serialMock.device.replies }));
          const bytes = Buffer.from(seen.written).toString('latin1');
          if (protocol === 2) {
            // GET (the device holds none), the encoder's version-2 SET, GET: the C receiver's read-back is the packet, bit for bit.
            assert.equal(bytes, dev.encodeGet() + set.line + dev.encodeGet(), 'the page wrote GET, the version-2 SET and GET');
            assert.equal(seen.replies.length, 3, seen.replies.join(''));
            assert.equal(seen.replies[0], dev.frame('MAGCAL,1,NAK,EMPTY'));
            assert.equal(seen.replies[1], dev.frame(`MAGCAL,2,ACK,${id},${set.crc}`));
            const held = dev.parseLine(seen.replies[2]);
            assert.ok(held.ok && held.version === 2 && held.verb === 'CAL', seen.replies[2]);
            assert.deepEqual(held.fields.slice(0, 2), [id, set.crc], 'the receiver holds this packet (its id and CRC)');
            const sent = set.line.slice(1, set.line.lastIndexOf('*')).split(',').slice(4).map(Number);
            const back2 = held.fields.slice(2).map(Number);
            const nv = 13 + 2 * carried.order;
            assert.equal(back2.length, nv, 'K, b, the offset flag and offset, the order, C0 and a_k, b_k');
            for (let i = 0; i < sent.length; i++) {
              const a = new Float64Array([sent[i]]), b = new Float64Array([back2[i]]);
              assert.deepEqual(new Uint8Array(b.buffer), new Uint8Array(a.buffer), `value ${i}: ${back2[i]} read back for ${sent[i]}`);
            }
            assert.match(result, new RegExp(`^Stored on the device as ${id} and read back equal \\(${nv} values`));
            assert.doesNotMatch(result, /version 1|stays on the host/);
            console.log(`# the page's Send: the C receiver (protocol 2) stored ${id} and read back its ${nv} values bit for bit`);
          } else {
            // The version-2 SET refused with NAK,VERSION; the page falls back to version 1 and says the correction stays here.
            const v1 = dev.encodeSet(back, { id, version: 1 });
            assert.equal(bytes, dev.encodeGet() + set.line + v1.line + dev.encodeGet(), 'GET, the version-2 SET, the version-1 SET, GET');
            assert.equal(seen.replies[1], dev.frame('MAGCAL,1,NAK,VERSION'));
            assert.equal(seen.replies[2], dev.frame(`MAGCAL,1,ACK,${id},${v1.crc}`));
            const rb = dev.checkReadBack(dev.parseLine(seen.replies[3]), v1);
            assert.ok(rb.ok && rb.values.length === 11, rb.problems.join('; '));
            assert.match(result, /read back equal \(11 values within float precision\); the device speaks protocol version 1 only \(NAK VERSION to version 2\).*roll correction \(order \d\).*stays on the host/);
            console.log(`# the page's Send to a version-1 C receiver: ${result}`);
          }
          await page.locator('#send-dialog').screenshot({ path: `${OUT}46-send-correction-v${protocol}.png` });
          await page.click('#send-close');
        }
      } finally {
        await relay.detach();
      }
      assert.deepEqual(relay.stderr, [], 'the receivers wrote nothing on stderr');
    }
    assert.deepEqual(errors, []);
  } finally {
    await context.close();
  }
});
