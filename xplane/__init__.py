"""The X-Plane 10/11/12 UDP link: the message codec, the dataref catalogues per version, the
asyncio link and the fake X-Plane peer; ``docs/xplane.md`` describes them."""
