"""The live planning service: the terminal's events in, every crane's next jobs out.

``yardopt serve`` keeps one day in a database (SQLite or PostgreSQL, one schema,
migrated by Alembic), takes events and crane completions over a JSON API, re-plans in
the background with :func:`yardopt.day.replanning.replan` (warm from the plan being
worked) and commits each validated plan as a new version, which the plan board and
the cranes' work-order lists read. ``docs/service.md`` is the user's guide.

The modules, each one purpose: :mod:`~yardopt.service.schema` (the tables),
:mod:`~yardopt.service.database` (engines and migrations), :mod:`~yardopt.service.codec`
(plans as stored), :mod:`~yardopt.service.tokens` (access), :mod:`~yardopt.service.clock`
(the day's clock), :mod:`~yardopt.service.store` (every read and write of the state),
:mod:`~yardopt.service.views` (what the API answers), :mod:`~yardopt.service.planner`
(the background re-planning) and :mod:`~yardopt.service.app` (the ASGI app).
"""
