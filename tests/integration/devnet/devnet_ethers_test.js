// ethers.js against `swarm devnet --nodes 3`: deploys a solc-compiled contract, sends transactions the test
// signs, waits for receipts, reads values with eth_call, filters logs with eth_getLogs, and reads the native
// token's balanceOf. Every node is checked to agree; the devnet is stopped at the end (and on any failure) and
// must exit 0 with every node process gone.
//
//   node devnet_ethers_test.js --swarm BIN --node-bin BIN --modules DIR --out DIR [--timeout-ms N]
//
// --modules is tests/solidity/node_modules (the pinned ethers 6 and solc). Exits 0 on success, 1 on failure.
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');
const assert = require('assert');

function arg(name, fallback) {
    const i = process.argv.indexOf(name);
    if (i < 0 || i + 1 >= process.argv.length) {
        if (fallback !== undefined) return fallback;
        console.error(`missing ${name}`);
        process.exit(2);
    }
    return process.argv[i + 1];
}

const swarmBin = arg('--swarm');
const nodeBin = arg('--node-bin');
const modules = path.resolve(arg('--modules'));
const outDir = arg('--out');
const timeoutMs = Number(arg('--timeout-ms', '90000'));

const { ethers } = require(path.join(modules, 'ethers'));
const solc = require(path.join(modules, 'solc'));

const SOURCE = `
// SPDX-License-Identifier: MIT
pragma solidity 0.8.28;
contract Counter {
    uint256 public value;
    address public owner;
    event Set(address indexed by, uint256 indexed newValue, uint256 oldValue);
    constructor(uint256 initial) { value = initial; owner = msg.sender; }
    function set(uint256 v) external {
        require(v != 13, "Counter: unlucky");
        emit Set(msg.sender, v, value);
        value = v;
    }
    function add(uint256 a, uint256 b) external pure returns (uint256) { return a + b; }
}`;

function compile() {
    const input = {
        language: 'Solidity',
        sources: { 'Counter.sol': { content: SOURCE } },
        settings: {
            evmVersion: 'cancun',
            optimizer: { enabled: true, runs: 200 },
            outputSelection: { '*': { '*': ['abi', 'evm.bytecode.object'] } },
        },
    };
    const out = JSON.parse(solc.compile(JSON.stringify(input)));
    const errors = (out.errors || []).filter((e) => e.severity === 'error');
    if (errors.length) throw new Error(errors.map((e) => e.formattedMessage).join('\n'));
    const c = out.contracts['Counter.sol'].Counter;
    return { abi: c.abi, bytecode: '0x' + c.evm.bytecode.object };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function alive(pid) {
    try {
        process.kill(pid, 0);
        return true;
    } catch (e) {
        return false;
    }
}

async function waitFor(what, fn, ms) {
    const deadline = Date.now() + ms;
    for (;;) {
        const v = await fn();
        if (v) return v;
        if (Date.now() > deadline) throw new Error(`timed out waiting for ${what}`);
        await sleep(100);
    }
}

async function main() {
    fs.rmSync(outDir, { recursive: true, force: true });
    const devnet = spawn(swarmBin, ['devnet', '--nodes', '3', '--period', '1', '--out', outDir, '--node-bin', nodeBin], {
        stdio: ['ignore', 'pipe', 'pipe'],
    });
    let devnetOutput = '';
    devnet.stdout.on('data', (d) => (devnetOutput += d));
    devnet.stderr.on('data', (d) => (devnetOutput += d));
    let exited = null;
    const exitPromise = new Promise((resolve) =>
        devnet.on('exit', (code, signal) => {
            exited = { code, signal };
            resolve(exited);
        }),
    );
    const watchdog = setTimeout(() => {
        console.error(`test timed out after ${timeoutMs} ms`);
        devnet.kill('SIGKILL');
        process.exit(1);
    }, timeoutMs);

    let info = null;
    try {
        const infoPath = path.join(outDir, 'devnet.json');
        info = await waitFor(
            'devnet.json',
            () => {
                if (exited) throw new Error(`swarm devnet exited early (${JSON.stringify(exited)}):\n${devnetOutput}`);
                return fs.existsSync(infoPath) ? JSON.parse(fs.readFileSync(infoPath, 'utf8')) : null;
            },
            30000,
        );
        assert.strictEqual(info.nodes.length, 3);
        assert.match(devnetOutput, /ready /);

        const network = new ethers.Network('swarm', info.chainId);
        const providers = info.nodes.map((n) => new ethers.JsonRpcProvider(n.rpc, network, { staticNetwork: network, polling: true, pollingInterval: 250 }));
        const [p0, p1, p2] = providers;
        const key = JSON.parse(fs.readFileSync(info.nodes[0].keyFile, 'utf8'));
        // ethers caches identical requests for 250 ms (cacheTimeout), so two sends within that time would both
        // read the same "pending" nonce; a NonceManager counts locally, as scripts against anvil or geth do.
        const wallet = new ethers.NonceManager(new ethers.Wallet(key.privateKey, p0));
        wallet.address = await wallet.getAddress();
        assert.strictEqual(wallet.address.toLowerCase(), info.nodes[0].signer.toLowerCase());
        const other = info.nodes[1].signer;

        // Every node answers for the same chain.
        for (const p of providers) assert.strictEqual((await p.getNetwork()).chainId, BigInt(info.chainId));
        await waitFor('block 1', async () => (await p0.getBlockNumber()) >= 1, 15000);

        // Deploy a solc-compiled contract with a signed creation transaction.
        const { abi, bytecode } = compile();
        const factory = new ethers.ContractFactory(abi, bytecode, wallet);
        const counter = await factory.deploy(7n);
        const deployTx = counter.deploymentTransaction();
        const deployReceipt = await deployTx.wait(1, 20000);
        assert.strictEqual(deployReceipt.status, 1);
        const address = await counter.getAddress();
        assert.strictEqual(address, ethers.getCreateAddress({ from: wallet.address, nonce: deployTx.nonce }));
        console.log(`deployed Counter at ${address} in block ${deployReceipt.blockNumber}`);

        // The code reached every node.
        for (const p of providers)
            await waitFor('code on every node', async () => (await p.getCode(address)) !== '0x', 15000);

        // eth_call through ethers, on another node.
        const view1 = new ethers.Contract(address, abi, p1);
        assert.strictEqual(await view1.value(), 7n);
        assert.strictEqual((await view1.owner()).toLowerCase(), wallet.address.toLowerCase());
        assert.strictEqual(await view1.add(2n, 40n), 42n);

        // A signed transaction, its receipt and its log.
        const tx = await counter.set(42n);
        const receipt = await tx.wait(1, 20000);
        assert.strictEqual(receipt.status, 1);
        assert.strictEqual(receipt.logs.length, 1);
        const parsed = counter.interface.parseLog(receipt.logs[0]);
        assert.strictEqual(parsed.name, 'Set');
        assert.strictEqual(parsed.args.newValue, 42n);
        assert.strictEqual(parsed.args.oldValue, 7n);
        await waitFor('value 42 on node 2', async () => (await new ethers.Contract(address, abi, p2).value()) === 42n, 15000);

        // A reverting call: estimateGas / eth_call surface the revert reason.
        await assert.rejects(counter.set.staticCall(13n), (e) => {
            assert.match(String(e.reason || e.shortMessage || e.message), /unlucky/);
            return true;
        });

        // Two more transactions, sent back to back (consecutive nonces).
        const t2 = await counter.set(100n);
        const t3 = await counter.set(101n);
        const [r2, r3] = [await t2.wait(1, 20000), await t3.wait(1, 20000)];
        assert.strictEqual(r2.status, 1);
        assert.strictEqual(r3.status, 1);

        // eth_getLogs: by address and event topic over the whole range, then by an indexed argument.
        const setTopic = counter.interface.getEvent('Set').topicHash;
        const logs = await p1.getLogs({ address, topics: [setTopic], fromBlock: 0, toBlock: 'latest' });
        assert.deepStrictEqual(
            logs.map((l) => counter.interface.parseLog(l).args.newValue),
            [42n, 100n, 101n],
        );
        const only100 = await p2.getLogs({ address, topics: [setTopic, null, ethers.toBeHex(100n, 32)], fromBlock: 0 });
        assert.strictEqual(only100.length, 1);
        assert.strictEqual(only100[0].transactionHash, t2.hash);
        const byBlock = await p0.getLogs({ address, fromBlock: receipt.blockNumber, toBlock: receipt.blockNumber });
        assert.strictEqual(byBlock.length, 1);
        assert.strictEqual(byBlock[0].transactionHash, tx.hash);
        const queried = await p0.getTransactionReceipt(tx.hash);
        assert.strictEqual(queried.blockHash, receipt.blockHash);
        const fetched = await p2.getTransaction(tx.hash);
        assert.strictEqual(fetched.from.toLowerCase(), wallet.address.toLowerCase());

        // The native token, pre-deployed at genesis: read through its ABI file, then a signed transfer.
        const tokenAbi = JSON.parse(fs.readFileSync(info.contracts.token.abi, 'utf8'));
        const token = new ethers.Contract(info.contracts.token.address, tokenAbi, wallet);
        const initial = 100n * 10n ** 18n;
        assert.strictEqual(await token.balanceOf(wallet.address), initial);
        assert.strictEqual(await token.totalSupply(), initial * 3n);
        assert.strictEqual(await token.symbol(), 'SWARM');
        const ttx = await token.transfer(other, 5n * 10n ** 18n);
        const tr = await ttx.wait(1, 20000);
        assert.strictEqual(tr.status, 1);
        const transfers = await p2.getLogs({
            address: info.contracts.token.address,
            topics: [token.interface.getEvent('Transfer').topicHash],
            fromBlock: 0,
        });
        assert.strictEqual(transfers.length, 1);
        assert.strictEqual(token.interface.parseLog(transfers[0]).args.value, 5n * 10n ** 18n);
        await waitFor(
            'token balance on node 1',
            async () => (await new ethers.Contract(info.contracts.token.address, tokenAbi, p1).balanceOf(other)) === initial + 5n * 10n ** 18n,
            15000,
        );

        // All nodes agree on the block of the last transfer.
        for (const p of providers) {
            const b = await waitFor('the transfer block everywhere', () => p.getBlock(tr.blockNumber), 15000);
            assert.strictEqual(b.hash, tr.blockHash);
        }
        for (const p of providers) p.destroy();
        console.log('ethers.js against the devnet: all checks passed');
    } finally {
        clearTimeout(watchdog);
        if (!exited) devnet.kill('SIGTERM');
    }
    const st = await Promise.race([exitPromise, sleep(15000).then(() => null)]);
    if (!st) {
        devnet.kill('SIGKILL');
        throw new Error('swarm devnet did not stop within 15 s of SIGTERM');
    }
    assert.strictEqual(st.code, 0, `swarm devnet exit ${JSON.stringify(st)}:\n${devnetOutput}`);
    for (const n of info.nodes) assert.ok(!alive(n.pid), `node ${n.index} (pid ${n.pid}) still running`);
}

main().then(
    () => process.exit(0),
    (e) => {
        console.error('FAILED:', e && e.stack ? e.stack : e);
        process.exit(1);
    },
);
