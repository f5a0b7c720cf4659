// SPDX-License-Identifier: MIT
pragma solidity 0.8.28;

/// Deployed by Factory with CREATE2. Its functions fail in the ways the factory's try/catch blocks
/// distinguish: a revert with a reason string, and Panic(uint256) from division by zero and from assert.
contract Child {
    address public immutable factory;
    address public owner;
    uint256 public tag;

    constructor(address owner_, uint256 tag_) payable {
        require(owner_ != address(0), "Child: zero owner");
        factory = msg.sender;
        owner = owner_;
        tag = tag_;
    }

    function fail(string calldata reason) external pure {
        revert(reason);
    }

    function divide(uint256 a, uint256 b) external pure returns (uint256) {
        return a / b;
    }

    function checkNonZero(uint256 x) external pure returns (uint256) {
        assert(x != 0);
        return x;
    }
}

/// Deploys Child with CREATE2 (new Child{salt: s}), checks the address against its own prediction
/// keccak256(0xff ++ this ++ salt ++ keccak256(initcode))[12:], and records what try/catch caught.
contract Factory {
    event Deployed(address indexed child, bytes32 indexed salt, address predicted);
    event CaughtReason(string reason);
    event CaughtPanic(uint256 code);
    event CaughtLowLevel(bytes data);
    event Succeeded(uint256 result);

    Child public lastChild;
    string public lastReason;
    uint256 public lastPanic;
    uint256 public caughtCount;

    function predict(bytes32 salt, address owner_, uint256 tag_) public view returns (address) {
        bytes memory initcode = abi.encodePacked(type(Child).creationCode, abi.encode(owner_, tag_));
        bytes32 h = keccak256(abi.encodePacked(bytes1(0xff), address(this), salt, keccak256(initcode)));
        return address(uint160(uint256(h)));
    }

    /// Deploys a Child owned by the caller, forwarding the call's value to it.
    function deploy(bytes32 salt, uint256 tag_) external payable returns (address) {
        address predicted = predict(salt, msg.sender, tag_);
        Child c = new Child{salt: salt, value: msg.value}(msg.sender, tag_);
        require(address(c) == predicted, "Factory: CREATE2 address mismatch");
        lastChild = c;
        emit Deployed(address(c), salt, predicted);
        return address(c);
    }

    /// Calls lastChild.fail(reason) and returns the reason caught by `catch Error`.
    function tryFail(string calldata reason) external returns (string memory) {
        try lastChild.fail(reason) {
            revert("Factory: expected a revert");
        } catch Error(string memory caught) {
            lastReason = caught;
            caughtCount += 1;
            emit CaughtReason(caught);
            return caught;
        }
    }

    /// Calls lastChild.divide(a, b): the quotient on success, the panic code caught by `catch Panic`
    /// (0x12 for b == 0) otherwise.
    function tryDivide(uint256 a, uint256 b) external returns (bool ok, uint256 result, uint256 panicCode) {
        try lastChild.divide(a, b) returns (uint256 q) {
            emit Succeeded(q);
            return (true, q, 0);
        } catch Panic(uint256 code) {
            lastPanic = code;
            caughtCount += 1;
            emit CaughtPanic(code);
            return (false, 0, code);
        }
    }

    /// Calls lastChild.checkNonZero(x): the panic code of a failed assert (0x01) is caught.
    function tryAssert(uint256 x) external returns (uint256 panicCode) {
        try lastChild.checkNonZero(x) returns (uint256) {
            return 0;
        } catch Panic(uint256 code) {
            lastPanic = code;
            caughtCount += 1;
            emit CaughtPanic(code);
            return code;
        }
    }

    /// Tries a CREATE2 deployment: returns (true, child, "") on success; (false, 0, reason) when the Child
    /// constructor reverts with a reason; (false, 0, raw data) for any other failure, e.g. an address
    /// collision with an existing contract, which leaves no revert data.
    function tryDeploy(bytes32 salt, address owner_, uint256 tag_)
        external
        returns (bool ok, address child, string memory reason, bytes memory data)
    {
        try new Child{salt: salt}(owner_, tag_) returns (Child c) {
            return (true, address(c), "", "");
        } catch Error(string memory caught) {
            caughtCount += 1;
            emit CaughtReason(caught);
            return (false, address(0), caught, "");
        } catch (bytes memory raw) {
            caughtCount += 1;
            emit CaughtLowLevel(raw);
            return (false, address(0), "", raw);
        }
    }
}
