// Generates the golden vectors read by tests/vm/abi/abi_vectors_test.cpp:
//   ethers_vectors.json  ABI encodings, selectors, event logs and revert data computed by ethers v6
//   solc_vectors.json    the JSON ABI and method identifiers that solc prints for tests/vm/abi/probe.sol
// The test does not need npm; this script is only for regenerating the files. To run it:
//   mkdir -p /tmp/abi-gen && cd /tmp/abi-gen && npm init -y && npm install ethers@6 solc@0.8.26
//   NODE_PATH=/tmp/abi-gen/node_modules node <repo>/tests/vm/abi/gen_ethers_vectors.js
// It writes both files next to itself.
'use strict';
const fs = require('fs');
const path = require('path');
const { AbiCoder, Interface, id, keccak256, toUtf8Bytes, version: ethersVersion } = require('ethers');
const solc = require('solc');

const coder = AbiCoder.defaultAbiCoder();
const here = __dirname;

// Values are written in a type-directed JSON form the C++ test reads back: integers as decimal strings,
// address/bytes/bytesN as 0x-hex, strings as strings, bools as bools, arrays and tuples as arrays.
function toJsonValue(v) {
  if (typeof v === 'bigint') return v.toString();
  if (typeof v === 'number') return String(v);
  if (Array.isArray(v)) return v.map(toJsonValue);
  return v;
}

const longString = 'a string longer than thirty-two bytes, so it takes two words and some padding';
const unicode = 'h\u00e9llo \u2713 \u65e5\u672c \ud83d\ude80';
const bytes33 = '0x' + '11'.repeat(33);
const bytes32 = '0x' + 'ab'.repeat(32);
const addr = '0xcd2a3d9f938e13cd947ec05abc7fe734df8dd826';
const addr2 = '0x000000000000000000000000000000000000dead';
const U256MAX = (1n << 256n) - 1n;
const I256MIN = -(1n << 255n);
const I256MAX = (1n << 255n) - 1n;

const cases = [
  ['uint_edges', ['uint8', 'uint16', 'uint24', 'uint64', 'uint128', 'uint256', 'uint256'],
    [255n, 65535n, 0n, (1n << 64n) - 1n, 1n << 127n, U256MAX, 0n]],
  ['int_edges', ['int8', 'int8', 'int24', 'int40', 'int64', 'int128', 'int256', 'int256', 'int256'],
    [-128n, 127n, -1n, -549755813888n, -(1n << 63n), (1n << 127n) - 1n, I256MIN, I256MAX, -1n]],
  ['address_bool', ['address', 'bool', 'bool', 'address'], [addr, true, false, addr2]],
  ['fixed_bytes', ['bytes1', 'bytes4', 'bytes20', 'bytes31', 'bytes32'],
    ['0xff', '0xa9059cbb', addr, '0x' + '01'.repeat(31), bytes32]],
  ['dynamic_bytes_lengths', ['bytes', 'bytes', 'bytes', 'bytes', 'bytes'],
    ['0x', '0x' + '22'.repeat(31), bytes32, bytes33, '0x' + 'cd'.repeat(64)]],
  ['strings', ['string', 'string', 'string'], ['', longString, unicode]],
  ['empty_and_small_arrays', ['uint256[]', 'uint256[]', 'int8[3]', 'bool[2]'],
    [[], [1n, 2n, 3n], [-1n, 0n, -128n], [true, false]]],
  ['string_array', ['string[]'], [['a', '', longString, unicode]]],
  ['bytes_fixed_array', ['bytes[2]', 'bytes32[]'], [['0x01', bytes33], [bytes32, '0x' + '00'.repeat(32)]]],
  ['nested_dynamic_arrays', ['uint256[][]', 'uint8[][][]'], [[[1n, 2n], [], [3n]], [[[1n], [2n, 3n]], [], [[]]]]],
  ['fixed_of_dynamic', ['string[][2]', 'uint256[2][]'], [[['x', 'y'], []], [[1n, 2n], [3n, 4n], [5n, 6n]]]],
  ['tuple_with_string', ['(uint256,string)'], [[42n, 'hello']]],
  ['tuple_array', ['(uint256,string)[]'], [[[1n, 'one'], [2n, ''], [3n, longString]]]],
  ['nested_tuples', ['(int256,(bool,bytes)[],address)[2]'],
    [[[-5n, [[true, '0x'], [false, '0xdeadbeef']], addr], [7n, [], addr2]]]],
  ['static_tuple_array', ['(uint256,bool,bytes32)[3]'],
    [[[1n, true, bytes32], [2n, false, bytes32], [U256MAX, true, '0x' + '00'.repeat(32)]]]],
  ['mixed_params', ['uint256', 'string', 'bytes', 'int16[]', '(string,uint8)', 'address[]'],
    [291n, 'Hello, world!', '0x1234567890', [-300n, 300n], ['tag', 7n], [addr, addr2]]],
  ['report', ['int256', 'int256', 'uint8'], [-1500000n, 2750000n, 2n]],
  ['tuple_of_fixed_and_string_in_dyn', ['(uint256[2],string)[2][]'],
    [[[[[1n, 2n], 'a'], [[3n, 4n], 'b']], [[[5n, 6n], ''], [[7n, 8n], longString]]]]],
  ['empty_params', [], []],
];

const encodings = cases.map(([name, types, values]) => ({
  name, types, values: toJsonValue(values), encoded: coder.encode(types, values),
}));

const signatures = [
  'transfer(address,uint256)', 'submitReport(int256,int256,uint8)', 'balanceOf(address)',
  'pts((int256,int256,string)[],(int256,int256,string))', 'f()', 'Error(string)', 'Panic(uint256)',
];
const selectors = signatures.map((s) => ({ signature: s, selector: id(s).slice(0, 10), hash: id(s) }));

const iface = new Interface([
  'event Reward(uint256 indexed reportId, address indexed robot, int256 amount)',
  'event Note(string indexed topic, bytes indexed blob, string text)',
  // ethers' human-readable form has no "anonymous"; the JSON fragment does.
  { type: 'event', name: 'Anon', anonymous: true, inputs: [
    { name: 'a', type: 'bytes32', indexed: true }, { name: 'b', type: 'uint8', indexed: true },
    { name: 'c', type: 'string', indexed: false }] },
  'event Transfer(address indexed from, address indexed to, uint256 value)',
  'function submitReport(int256 x, int256 y, uint8 kind) returns (uint256 id)',
  'error Error(string)',
  'error Panic(uint256)',
  'error Bad(uint256 code, string why)',
]);
const events = [
  ['event Reward(uint256 indexed reportId, address indexed robot, int256 amount)', 'Reward', [17n, addr, -250n]],
  ['event Note(string indexed topic, bytes indexed blob, string text)', 'Note', ['landmark', '0x0102', 'seen']],
  ['event Anon(bytes32 indexed a, uint8 indexed b, string c) anonymous', 'Anon', [bytes32, 9n, longString]],
  ['event Transfer(address indexed from, address indexed to, uint256 value)', 'Transfer', [addr, addr2, 10n ** 18n]],
].map(([signature, name, values]) => {
  const log = iface.encodeEventLog(name, values);
  return { signature, values: toJsonValue(values), topics: log.topics, data: log.data };
});

const call = {
  signature: 'function submitReport(int256 x, int256 y, uint8 kind) returns (uint256 id)',
  args: toJsonValue([-1500000n, 2750000n, 2n]),
  calldata: iface.encodeFunctionData('submitReport', [-1500000n, 2750000n, 2n]),
  returns: toJsonValue([12345n]),
  returndata: iface.encodeFunctionResult('submitReport', [12345n]),
};

const reverts = {
  error_string: [
    { message: '', data: iface.encodeErrorResult('Error', ['']) },
    { message: 'not enough deposit', data: iface.encodeErrorResult('Error', ['not enough deposit']) },
    { message: longString, data: iface.encodeErrorResult('Error', [longString]) },
  ],
  panic: [0x01n, 0x11n, 0x12n, 0x32n].map((c) => ({ code: c.toString(), data: iface.encodeErrorResult('Panic', [c]) })),
  custom: {
    signature: 'error Bad(uint256 code, string why)',
    args: toJsonValue([3n, 'why not']),
    data: iface.encodeErrorResult('Bad', [3n, 'why not']),
  },
};

fs.writeFileSync(path.join(here, 'ethers_vectors.json'), JSON.stringify({
  note: 'Generated by tests/vm/abi/gen_ethers_vectors.js with ethers ' + ethersVersion +
        ' (AbiCoder.encode, id, Interface.encodeEventLog/encodeFunctionData/encodeErrorResult). Do not edit.',
  encodings, selectors, events, call, reverts,
}, null, 1) + '\n');

const source = fs.readFileSync(path.join(here, 'probe.sol'), 'utf8');
const input = {
  language: 'Solidity',
  sources: { 'probe.sol': { content: source } },
  settings: { outputSelection: { '*': { '*': ['abi', 'evm.methodIdentifiers'] } } },
};
const out = JSON.parse(solc.compile(JSON.stringify(input)));
const errors = (out.errors || []).filter((e) => e.severity === 'error');
if (errors.length) throw new Error(errors.map((e) => e.formattedMessage).join('\n'));
const probe = out.contracts['probe.sol'].Probe;
fs.writeFileSync(path.join(here, 'solc_vectors.json'), JSON.stringify({
  note: 'Generated by tests/vm/abi/gen_ethers_vectors.js from tests/vm/abi/probe.sol with solc ' + solc.version() +
        '. "abi" is solc\'s JSON ABI exactly as printed. Do not edit.',
  abi: JSON.stringify(probe.abi),
  methodIdentifiers: probe.evm.methodIdentifiers,
  eventTopics: Object.fromEntries(new Interface(probe.abi).fragments
    .filter((f) => f.type === 'event' && !f.anonymous).map((f) => [f.format('sighash'), f.topicHash])),
}, null, 1) + '\n');
