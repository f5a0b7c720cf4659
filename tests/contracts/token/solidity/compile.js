// Compiles the Solidity sources beside this file with the npm `solc` package and writes, per contract,
// build/<Contract>.json with abi, bytecode (creation), deployedBytecode (runtime) and storageLayout.
// The build/ outputs are committed: the C++ tests read them, so the build needs no node.
//
//   npm install solc@0.8.28        (in a scratch folder or tests/solidity)
//   NODE_PATH=<that folder>/node_modules node tests/contracts/token/solidity/compile.js
'use strict';
const fs = require('fs');
const path = require('path');
const solc = require('solc');

const dir = __dirname;
const sources = {};
for (const f of fs.readdirSync(dir).filter((f) => f.endsWith('.sol')).sort()) {
    sources[f] = { content: fs.readFileSync(path.join(dir, f), 'utf8') };
}
const input = {
    language: 'Solidity',
    sources,
    settings: {
        evmVersion: 'cancun',
        optimizer: { enabled: true, runs: 200 },
        outputSelection: { '*': { '*': ['abi', 'evm.bytecode.object', 'evm.deployedBytecode.object', 'storageLayout'] } },
    },
};
const output = JSON.parse(solc.compile(JSON.stringify(input)));
let failed = false;
for (const e of output.errors || []) {
    console.error(e.formattedMessage);
    if (e.severity === 'error') failed = true;
}
if (failed) process.exit(1);
fs.mkdirSync(path.join(dir, 'build'), { recursive: true });
for (const [file, contracts] of Object.entries(output.contracts)) {
    for (const [name, c] of Object.entries(contracts)) {
        if (c.evm.deployedBytecode.object.length === 0) continue;  // interfaces
        const out = {
            compiler: 'solc ' + solc.version(),
            source: file,
            abi: c.abi,
            bytecode: c.evm.bytecode.object,
            deployedBytecode: c.evm.deployedBytecode.object,
            storageLayout: c.storageLayout.storage.map((s) => ({ label: s.label, slot: s.slot, offset: s.offset, type: s.type })),
        };
        fs.writeFileSync(path.join(dir, 'build', name + '.json'), JSON.stringify(out, null, 1) + '\n');
        console.log(name + ': ' + c.evm.deployedBytecode.object.length / 2 + ' bytes of runtime code');
    }
}
