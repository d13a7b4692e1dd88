"""Alembic's environment: the service runs the migrations itself
(:func:`yardopt.service.database.migrate`), on the connection it hands over."""

from __future__ import annotations

from alembic import context

from yardopt.service.schema import metadata

connection = context.config.attributes["connection"]
context.configure(connection=connection, target_metadata=metadata, render_as_batch=True)
with context.begin_transaction():
    context.run_migrations()
