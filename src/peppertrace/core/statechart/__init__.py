"""Statechart engine: YAML statecharts run by the transitions HierarchicalMachine."""
