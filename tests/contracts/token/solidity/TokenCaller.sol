// SPDX-License-Identifier: MIT
pragma solidity ^0.8.20;

interface IERC20 {
    function transfer(address to, uint256 amount) external returns (bool);
    function transferFrom(address from, address to, uint256 amount) external returns (bool);
    function balanceOf(address account) external view returns (uint256);
    function decimals() external view returns (uint8);
}

/// A Solidity contract that uses a token only through IERC20, to show that a native token looks like any
/// other: it holds tokens, pays them out, pulls approved tokens in, and catches the token's reverts.
contract TokenCaller {
    event Paid(address indexed token, address indexed to, uint256 amount);

    /// Pays from this contract's balance; a revert of the token propagates with its reason.
    function pay(address token, address to, uint256 amount) external returns (bool) {
        bool ok = IERC20(token).transfer(to, amount);
        emit Paid(token, to, amount);
        return ok;
    }

    /// Like pay, but reports a failure instead of reverting.
    function tryPay(address token, address to, uint256 amount) external returns (bool ok, string memory reason) {
        try IERC20(token).transfer(to, amount) returns (bool r) {
            return (r, "");
        } catch Error(string memory why) {
            return (false, why);
        } catch (bytes memory) {
            return (false, "no reason");
        }
    }

    /// Moves `amount` from `from` to this contract (needs an allowance).
    function pull(address token, address from, uint256 amount) external returns (bool) {
        return IERC20(token).transferFrom(from, address(this), amount);
    }

    /// The token's view functions through the interface (a STATICCALL).
    function balanceOf(address token, address account) external view returns (uint256) {
        return IERC20(token).balanceOf(account);
    }

    function decimalsOf(address token) external view returns (uint8) {
        return IERC20(token).decimals();
    }
}
