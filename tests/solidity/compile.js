// Compiles every contracts/*.sol with the pinned npm `solc` (standard JSON, optimizer on, Cancun) and
// writes <out>/<Contract>.json with abi, bytecode (creation code) and deployedBytecode (runtime code) for
// each contract that has code.
//
//   node tests/solidity/compile.js <out-dir>
//
// The build runs it (tests/solidity/CMakeLists.txt) with the CMake build directory as <out-dir>; solc comes
// from tests/solidity/node_modules (scripts/setup runs `npm ci` there). Exits non-zero on any compiler
// error, so a broken source fails the build.
'use strict';
const fs = require('fs');
const path = require('path');

const outDir = process.argv[2];
if (!outDir) {
    console.error('usage: node compile.js <out-dir>');
    process.exit(2);
}

let solc;
try {
    solc = require('solc');
} catch (e) {
    console.error('compile.js: the npm package solc is missing; run scripts/setup (npm ci in tests/solidity)');
    process.exit(1);
}

const contractsDir = path.join(__dirname, 'contracts');
const sources = {};
for (const f of fs.readdirSync(contractsDir).filter((f) => f.endsWith('.sol')).sort()) {
    sources[f] = { content: fs.readFileSync(path.join(contractsDir, f), 'utf8') };
}

const input = {
    language: 'Solidity',
    sources,
    settings: {
        evmVersion: 'cancun',
        optimizer: { enabled: true, runs: 200 },
        outputSelection: { '*': { '*': ['abi', 'evm.bytecode.object', 'evm.deployedBytecode.object'] } },
    },
};

const output = JSON.parse(solc.compile(JSON.stringify(input)));
let failed = false;
for (const e of output.errors || []) {
    console.error(e.formattedMessage);
    if (e.severity === 'error') failed = true;
}
if (failed) process.exit(1);

fs.mkdirSync(outDir, { recursive: true });
for (const [file, contracts] of Object.entries(output.contracts)) {
    for (const [name, c] of Object.entries(contracts)) {
        if (c.evm.bytecode.object.length === 0) continue;  // interfaces and abstract contracts
        const artifact = {
            contractName: name,
            sourceName: file,
            compiler: 'solc ' + solc.version(),
            abi: c.abi,
            bytecode: '0x' + c.evm.bytecode.object,
            deployedBytecode: '0x' + c.evm.deployedBytecode.object,
        };
        fs.writeFileSync(path.join(outDir, name + '.json'), JSON.stringify(artifact, null, 1) + '\n');
    }
}
