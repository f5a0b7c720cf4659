// SPDX-License-Identifier: MIT
// An interface exercising every ABI entry kind, compiled by gen_ethers_vectors.js to produce
// solc_vectors.json (its JSON ABI and selectors). Never deployed.
pragma solidity ^0.8.0;

contract Probe {
    struct Report {
        int256 x;
        int256 y;
        uint8 kind;
        string tag;
    }
    struct Cluster {
        Report[] reports;
        bytes32 id;
        uint64[3] weights;
    }

    event Reward(uint256 indexed reportId, address indexed robot, int256 amount);
    event Clustered(bytes32 indexed id, Report[] members);
    event Logged(string indexed note, bytes data) anonymous;

    error Unauthorized(address caller);
    error Insufficient(uint256 needed, uint256 available);

    constructor(uint256 deposit, address token) payable {}

    function submitReport(int256 x, int256 y, uint8 kind) external returns (uint256 reportId) {}
    function submitBatch(Report[] calldata reports, bytes calldata proof) external payable returns (bool ok) {}
    function cluster(bytes32 id) external view returns (Cluster memory c) {}
    function balanceOf(address owner) external view returns (uint256) {}
    function weights() external pure returns (int24[2][] memory w, bytes4 tag) {}
    function ping() external {}
    function ping(uint16 n) external returns (uint16) {}

    receive() external payable {}
    fallback() external payable {}
}
