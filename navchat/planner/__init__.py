"""Planning LTLf tasks over hierarchical maps: DFA, product search, AP-MDP, checking."""
