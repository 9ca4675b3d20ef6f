"""The mission dashboard: a read-only web page of the plan, its Esterel graph, the knowledge base, the
modules and the supervisor, fed by what the planning system's nodes already publish."""
