// SPDX-License-Identifier: MIT
pragma solidity ^0.8.20;

/// The solc-compiled twin of the native token (contracts/token): OpenZeppelin 4.9 ERC20 semantics and
/// revert reasons, the same storage layout slot for slot, and the same minter extension. The differential
/// tests run one sequence of calls against both and compare return data, revert data, logs and balances.
contract ReferenceToken {
    mapping(address => uint256) private _balances;                        // slot 0
    mapping(address => mapping(address => uint256)) private _allowances;  // slot 1
    uint256 private _totalSupply;                                         // slot 2
    string private _name;                                                 // slot 3
    string private _symbol;                                               // slot 4
    uint8 private _decimals;                                              // slot 5, byte 0
    address private _minter;                                              // slot 5, bytes 1..20

    event Transfer(address indexed from, address indexed to, uint256 value);
    event Approval(address indexed owner, address indexed spender, uint256 value);

    constructor(
        string memory name_,
        string memory symbol_,
        uint8 decimals_,
        address minter_,
        address[] memory holders,
        uint256[] memory amounts
    ) {
        require(holders.length == amounts.length, "Token: holders and amounts differ");
        _name = name_;
        _symbol = symbol_;
        _decimals = decimals_;
        _minter = minter_;
        for (uint256 i = 0; i < holders.length; ++i) {
            require(holders[i] != address(0), "ERC20: mint to the zero address");
            _totalSupply += amounts[i];
            _balances[holders[i]] += amounts[i];
        }
    }

    function name() public view returns (string memory) {
        return _name;
    }

    function symbol() public view returns (string memory) {
        return _symbol;
    }

    function decimals() public view returns (uint8) {
        return _decimals;
    }

    function totalSupply() public view returns (uint256) {
        return _totalSupply;
    }

    function balanceOf(address account) public view returns (uint256) {
        return _balances[account];
    }

    function allowance(address owner, address spender) public view returns (uint256) {
        return _allowances[owner][spender];
    }

    function minter() public view returns (address) {
        return _minter;
    }

    function transfer(address to, uint256 amount) public returns (bool) {
        _move(msg.sender, to, amount);
        return true;
    }

    function approve(address spender, uint256 amount) public returns (bool) {
        _setAllowance(msg.sender, spender, amount);
        return true;
    }

    function transferFrom(address from, address to, uint256 amount) public returns (bool) {
        uint256 current = _allowances[from][msg.sender];
        if (current != type(uint256).max) {
            require(current >= amount, "ERC20: insufficient allowance");
            unchecked {
                _setAllowance(from, msg.sender, current - amount);
            }
        }
        _move(from, to, amount);
        return true;
    }

    function mint(address to, uint256 amount) public {
        require(_minter != address(0) && msg.sender == _minter, "Token: caller is not the minter");
        require(to != address(0), "ERC20: mint to the zero address");
        _totalSupply += amount;
        unchecked {
            _balances[to] += amount;
        }
        emit Transfer(address(0), to, amount);
    }

    function burn(address from, uint256 amount) public {
        require(_minter != address(0) && msg.sender == _minter, "Token: caller is not the minter");
        require(from != address(0), "ERC20: burn from the zero address");
        uint256 balance = _balances[from];
        require(balance >= amount, "ERC20: burn amount exceeds balance");
        unchecked {
            _balances[from] = balance - amount;
            _totalSupply -= amount;
        }
        emit Transfer(from, address(0), amount);
    }

    function _move(address from, address to, uint256 amount) private {
        require(from != address(0), "ERC20: transfer from the zero address");
        require(to != address(0), "ERC20: transfer to the zero address");
        uint256 fromBalance = _balances[from];
        require(fromBalance >= amount, "ERC20: transfer amount exceeds balance");
        unchecked {
            _balances[from] = fromBalance - amount;
            _balances[to] += amount;
        }
        emit Transfer(from, to, amount);
    }

    function _setAllowance(address owner, address spender, uint256 amount) private {
        require(owner != address(0), "ERC20: approve from the zero address");
        require(spender != address(0), "ERC20: approve to the zero address");
        _allowances[owner][spender] = amount;
        emit Approval(owner, spender, amount);
    }
}
